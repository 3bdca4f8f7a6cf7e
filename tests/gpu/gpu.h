// GPU path of the plugin: runs the OCIO-generated GLSL of a processor off-screen (OSMesa, Mesa's
// software OpenGL) on a float image. The harness is real: it uploads the LUT textures OCIO
// asks for, sets every uniform, draws a full-frame quad and reads the float pixels back.
// Changing a dynamic value (the look's GradingPrimary exposure, or a host's own dynamic
// ExposureContrast) updates the uniforms only: the program is compiled once.
// Built when OSMesa is found (libosmesa6-dev): OTM_HAVE_OSMESA.
#pragma once

#include "core/image.h"

#include <OpenColorIO/OpenColorIO.h>

#include <memory>
#include <string>

namespace otm::plugin {

class GpuRenderer {
public:
    // Throws otm::Error when no context can be made or the shader does not compile; OCIO's own
    // errors (e.g. "Dynamic property already here") propagate as OCIO::Exception.
    GpuRenderer(OCIO_NAMESPACE::ConstProcessorRcPtr processor, int width, int height);
    ~GpuRenderer();
    GpuRenderer(const GpuRenderer&) = delete;
    GpuRenderer& operator=(const GpuRenderer&) = delete;

    bool has_dynamic(OCIO_NAMESPACE::DynamicPropertyType type) const;
    // The look's exposure (DYNAMIC_PROPERTY_GRADING_PRIMARY), in stops.
    void set_look_exposure(double stops);
    // A host's own dynamic exposure (DYNAMIC_PROPERTY_EXPOSURE), in stops.
    void set_host_exposure(double stops);
    // Renders RGBA float `in` (width x height) into `out`.
    void render(const Image& in, Image& out);
    unsigned program() const;
    std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace otm::plugin

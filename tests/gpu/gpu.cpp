#include "gpu/gpu.h"

#include "plugin.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>
#include <vector>

namespace otm::plugin {

namespace OCIO = OCIO_NAMESPACE;

struct GpuRenderer::Impl {
    OSMesaContext ctx = nullptr;
    std::vector<float> framebuffer;
    int w = 0, h = 0;
    GLuint prog = 0, image_tex = 0;
    std::vector<GLuint> textures;
    OCIO::GpuShaderDescRcPtr desc;

    void upload_uniforms() const
    {
        for (unsigned i = 0; i < desc->getNumUniforms(); ++i) {
            OCIO::GpuShaderDesc::UniformData d;
            const char* name = desc->getUniform(i, d);
            const GLint loc = glGetUniformLocation(prog, name);
            if (loc < 0)
                continue;
            switch (d.m_type) {
            case OCIO::UNIFORM_DOUBLE: glUniform1f(loc, GLfloat(d.m_getDouble())); break;
            case OCIO::UNIFORM_BOOL: glUniform1i(loc, GLint(d.m_getBool())); break;
            case OCIO::UNIFORM_FLOAT3: glUniform3fv(loc, 1, d.m_getFloat3().data()); break;
            case OCIO::UNIFORM_VECTOR_FLOAT:
                glUniform1fv(loc, GLsizei(d.m_vectorFloat.m_getSize()), d.m_vectorFloat.m_getVector());
                break;
            case OCIO::UNIFORM_VECTOR_INT:
                glUniform1iv(loc, GLsizei(d.m_vectorInt.m_getSize()), d.m_vectorInt.m_getVector());
                break;
            default: break;
            }
        }
    }
};

// A new texture on `unit`, bound to `target`, filtered as OCIO asks, clamped at the edges
static GLuint new_texture(GLenum target, GLint unit, OCIO::Interpolation interp)
{
    const GLint filter = interp == OCIO::INTERP_NEAREST ? GL_NEAREST : GL_LINEAR;
    GLuint t;
    glGenTextures(1, &t);
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(target, t);
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
    for (GLenum wrap : { GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R })
        glTexParameteri(target, wrap, GL_CLAMP_TO_EDGE);
    return t;
}

static GLuint compile(GLenum type, const std::string& src)
{
    GLuint s = glCreateShader(type);
    const char* p = src.c_str();
    glShaderSource(s, 1, &p, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw Error(std::string("gpu: shader does not compile: ") + log);
    }
    return s;
}

GpuRenderer::GpuRenderer(OCIO::ConstProcessorRcPtr processor, int width, int height) : impl_(new Impl)
{
    Impl& m = *impl_;
    m.w = width, m.h = height;
    // Off-screen float context
    m.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!m.ctx)
        throw Error("gpu: OSMesaCreateContextExt failed");
    m.framebuffer.assign(size_t(width) * height * 4, 0.0f);
    if (!OSMesaMakeCurrent(m.ctx, m.framebuffer.data(), GL_FLOAT, width, height))
        throw Error("gpu: OSMesaMakeCurrent with a float buffer failed");

    // The OCIO shader
    m.desc = OCIO::GpuShaderDesc::CreateShaderDesc();
    m.desc->setLanguage(OCIO::GPU_LANGUAGE_GLSL_1_3);
    m.desc->setFunctionName("OCIOMain");
    m.desc->setResourcePrefix("ocio_");
    processor->getDefaultGPUProcessor()->extractGpuShaderInfo(m.desc);
    const std::string frag = std::string("#version 130\nuniform sampler2D otm_image;\n") + m.desc->getShaderText()
                             + "\nvoid main() { gl_FragColor = OCIOMain(texture(otm_image, gl_TexCoord[0].st)); }\n";
    const std::string vert = "#version 130\nvoid main() { gl_TexCoord[0] = gl_MultiTexCoord0; gl_Position = gl_Vertex; }\n";
    m.prog = glCreateProgram();
    glAttachShader(m.prog, compile(GL_VERTEX_SHADER, vert));
    glAttachShader(m.prog, compile(GL_FRAGMENT_SHADER, frag));
    glLinkProgram(m.prog);
    GLint ok = 0;
    glGetProgramiv(m.prog, GL_LINK_STATUS, &ok);
    if (!ok)
        throw Error("gpu: program does not link");
    glUseProgram(m.prog);

    // LUT textures, units 1..n (unit 0 is the image)
    GLint unit = 1;
    for (unsigned i = 0; i < m.desc->getNum3DTextures(); ++i, ++unit) {
        const char *tex = nullptr, *sampler = nullptr;
        unsigned edge = 0;
        OCIO::Interpolation interp;
        m.desc->get3DTexture(i, tex, sampler, edge, interp);
        const float* values = nullptr;
        m.desc->get3DTextureValues(i, values);
        const GLuint t = new_texture(GL_TEXTURE_3D, unit, interp);
        glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB32F, GLsizei(edge), GLsizei(edge), GLsizei(edge), 0, GL_RGB, GL_FLOAT, values);
        glUniform1i(glGetUniformLocation(m.prog, sampler), unit);
        m.textures.push_back(t);
    }
    for (unsigned i = 0; i < m.desc->getNumTextures(); ++i, ++unit) {
        const char *tex = nullptr, *sampler = nullptr;
        unsigned tw = 0, th = 0;
        OCIO::GpuShaderDesc::TextureType channel;
        OCIO::Interpolation interp;
        m.desc->getTexture(i, tex, sampler, tw, th, channel, interp);
        const float* values = nullptr;
        m.desc->getTextureValues(i, values);
        const bool red = channel == OCIO::GpuShaderDesc::TEXTURE_RED_CHANNEL;
        const GLenum target = th > 1 ? GL_TEXTURE_2D : GL_TEXTURE_1D;
        const GLuint t = new_texture(target, unit, interp);
        if (target == GL_TEXTURE_2D)
            glTexImage2D(target, 0, red ? GL_R32F : GL_RGB32F, GLsizei(tw), GLsizei(th), 0, red ? GL_RED : GL_RGB, GL_FLOAT, values);
        else
            glTexImage1D(target, 0, red ? GL_R32F : GL_RGB32F, GLsizei(tw), 0, red ? GL_RED : GL_RGB, GL_FLOAT, values);
        glUniform1i(glGetUniformLocation(m.prog, sampler), unit);
        m.textures.push_back(t);
    }
    // The input image, unit 0, sampled at texel centres
    m.image_tex = new_texture(GL_TEXTURE_2D, 0, OCIO::INTERP_NEAREST);
    glUniform1i(glGetUniformLocation(m.prog, "otm_image"), 0);
    if (glGetError() != GL_NO_ERROR)
        throw Error("gpu: OpenGL error while setting up the OCIO shader");
}

GpuRenderer::~GpuRenderer()
{
    if (impl_ && impl_->ctx)
        OSMesaDestroyContext(impl_->ctx);
}

bool GpuRenderer::has_dynamic(OCIO::DynamicPropertyType type) const { return impl_->desc->hasDynamicProperty(type); }

void GpuRenderer::set_look_exposure(double stops)
{
    set_dynamic_exposure(impl_->desc->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY), stops);
}

void GpuRenderer::set_host_exposure(double stops)
{
    auto dp = impl_->desc->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_EXPOSURE);
    OCIO::DynamicPropertyValue::AsDouble(dp)->setValue(stops);
}

void GpuRenderer::render(const Image& in, Image& out)
{
    Impl& m = *impl_;
    if (in.width != m.w || in.height != m.h)
        throw Error("gpu: image size differs from the renderer's");
    OSMesaMakeCurrent(m.ctx, m.framebuffer.data(), GL_FLOAT, m.w, m.h);
    glUseProgram(m.prog);
    m.upload_uniforms();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.image_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, m.w, m.h, 0, GL_RGBA, GL_FLOAT, in.rgba.data());
    glViewport(0, 0, m.w, m.h);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0), glVertex2f(-1, -1);
    glTexCoord2f(1, 0), glVertex2f(1, -1);
    glTexCoord2f(1, 1), glVertex2f(1, 1);
    glTexCoord2f(0, 1), glVertex2f(-1, 1);
    glEnd();
    glFinish();
    out = in;
    glReadPixels(0, 0, m.w, m.h, GL_RGBA, GL_FLOAT, out.rgba.data());
    if (glGetError() != GL_NO_ERROR)
        throw Error("gpu: OpenGL error while rendering");
}

unsigned GpuRenderer::program() const { return impl_->prog; }

std::string GpuRenderer::renderer() const
{
    const GLubyte* r = glGetString(GL_RENDERER);
    return r ? reinterpret_cast<const char*>(r) : "unknown";
}

}  // namespace otm::plugin

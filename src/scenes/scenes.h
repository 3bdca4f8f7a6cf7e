// Built-in procedural HDR scenes: no downloaded data, deterministic for a given size (pure
// functions of pixel position with an integer hash for texture). Each is calibrated: the
// image's white_luminance says how many cd/m^2 a value of 1.0 is, and is written to the EXR
// `whiteLuminance` attribute.
//
//   sunlit_interior  a room lit through a window with the sun in view; > 7 orders of magnitude
//   night_street     street lamps at night; log-average luminance < 0.1 cd/m^2 (mesopic/scotopic)
//   overcast         flat overcast landscape; < 2 orders, normalisation alone suffices
//   lights           small very bright lights in a lit room, for bloom
#pragma once

#include "core/image.h"

#include <string>
#include <vector>

namespace otm {

struct SceneInfo {
    std::string name;
    std::string description;
};

const std::vector<SceneInfo>& scene_list();
// Throws otm::Error for an unknown name or a size outside [1, 16384].
Image make_scene(const std::string& name, int width, int height);

}  // namespace otm

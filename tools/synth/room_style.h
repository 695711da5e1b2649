// Room styles of `rig synth`: the classic bright procedural room, or a dark modern interior made
// from the same layout (grey concrete walls, dark wood floors, black and dark-grey furniture,
// uneven lighting). RN-Net trained on classic rooms alone keeps too little reflectance contrast
// in dim grey rooms such as lrg360's bedroom; dark rooms give it that part of the world.
#pragma once

#include <cstdint>
#include <string>

#include "tools/synth/scene.h"

namespace rig::synth {

enum class RoomStyle { Classic, Dark };

const char* roomStyleName(RoomStyle style);
// Throws rig::Error for anything but "classic" or "dark".
RoomStyle parseRoomStyle(const std::string& text);

// Repaints a generated room in the dark modern style and reweights its lights. Draws from its
// own generator seeded by `seed`, so the layout (and every classic room) stays as it was.
// Expects the shell's wall, floor and ceiling materials at indices 0, 1, 2 (generateRoom).
void applyDarkInteriorStyle(Scene& scene, uint32_t seed);

}  // namespace rig::synth

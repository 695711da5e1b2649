// Room styles of `rig synth`: the classic bright procedural room, or a dark modern interior made
// from the same layout (grey concrete walls, dark wood floors, black and dark-grey furniture,
// uneven lighting). RN-Net trained on classic rooms alone keeps too little reflectance contrast
// in dim grey rooms such as lrg360's bedroom; dark rooms give it that part of the world.
#pragma once

#include <cstdint>
#include <string>

#include "tools/synth/scene.h"

namespace rig::synth {

// Noir: the dark style with 3-5 floor-to-ceiling wardrobes added and four fifths of the
// furniture black (against half), for large black lacquered fronts like those of lrg360's bedroom.
// Classroom: generateClassroom's layout (desks in rows, a board, windows along one wall) in its
// own warm palette, not restyled.
enum class RoomStyle { Classic, Dark, Noir, Classroom };

const char* roomStyleName(RoomStyle style);
// Throws rig::Error for anything but "classic", "dark", "noir" or "classroom".
RoomStyle parseRoomStyle(const std::string& text);

// Repaints a generated room in the dark modern style and reweights its lights. Draws from its
// own generator seeded by `seed`, so the layout (and every classic room) stays as it was.
// Expects the shell's wall, floor and ceiling materials at indices 0, 1, 2 (generateRoom).
// blackShare: the share of furniture materials painted black.
constexpr double kDarkBlackShare = 0.5;
constexpr double kNoirBlackShare = 0.8;
void applyDarkInteriorStyle(Scene& scene, uint32_t seed, double blackShare = kDarkBlackShare);

// The wardrobes generateRoom places in a noir room: 3-5, from the seed.
inline int noirWardrobes(uint32_t seed) {
  return 3 + static_cast<int>(seed % 3);
}

}  // namespace rig::synth

#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace viewseq {

// Object classes of the paper's first stage. The numeric ids are stable: they are the pixel
// values of label images, the class ids of object SVMs and the ids in window-label files.
enum class ObjectClass : std::uint8_t {
  kVoid = 0,  // no label (outside the image, unfilled pixels)
  kSky = 1,
  kTree = 2,
  kBuilding = 3,
  kUniform = 4,  // ground, road, lawn
  kOther = 5,    // poles, benches, hedges, anything else
};

constexpr int kObjectClassCount = 5;  // sky .. other; kVoid is not a class
constexpr std::array<ObjectClass, kObjectClassCount> kObjectClasses = {
    ObjectClass::kSky, ObjectClass::kTree, ObjectClass::kBuilding, ObjectClass::kUniform,
    ObjectClass::kOther};

constexpr std::string_view ObjectClassName(ObjectClass c) {
  switch (c) {
    case ObjectClass::kVoid:
      return "void";
    case ObjectClass::kSky:
      return "sky";
    case ObjectClass::kTree:
      return "tree";
    case ObjectClass::kBuilding:
      return "building";
    case ObjectClass::kUniform:
      return "uniform";
    case ObjectClass::kOther:
      return "other";
  }
  return "void";
}

constexpr std::optional<ObjectClass> ObjectClassFromName(std::string_view name) {
  for (ObjectClass c : kObjectClasses) {
    if (ObjectClassName(c) == name) return c;
  }
  if (name == "void") return ObjectClass::kVoid;
  return std::nullopt;
}

// Display colours (B, G, R) for overlays, as in the paper's Fig. 8: tree green, building
// pink, uniform blue; sky is not marked (its colour is only used in legends).
constexpr std::array<std::uint8_t, 3> ObjectClassColorBgr(ObjectClass c) {
  switch (c) {
    case ObjectClass::kSky:
      return {235, 206, 135};
    case ObjectClass::kTree:
      return {40, 180, 40};
    case ObjectClass::kBuilding:
      return {180, 105, 255};
    case ObjectClass::kUniform:
      return {230, 120, 30};
    case ObjectClass::kOther:
      return {0, 200, 230};
    case ObjectClass::kVoid:
      return {0, 0, 0};
  }
  return {0, 0, 0};
}

}  // namespace viewseq

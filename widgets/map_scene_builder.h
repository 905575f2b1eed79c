#pragma once

#include "engine/io/dataset.h"
#include "engine/mapping/map.h"
#include "engine/world/scene.h"
#include "widgets/map_scene.h"

namespace viewseq::widgets {

// Fill a MapScene from engine objects. Pure functions, callable on any thread.

// The dataset's ground-truth trajectory (or its odometry path without one) as the truth
// line, and its posed frames as camera glyphs when `cameras` is set.
void AddDatasetToScene(const Dataset& dataset, bool cameras, MapScene* scene);
// Map points (colour and observation count), the estimated trajectory and keyframe glyphs.
void AddMapToScene(const Map& map, MapScene* scene);
// The world's ground-truth geometry: buildings, hedges and benches as boxes, poles as thin
// boxes, trees as trunk + crown.
void AddWorldToScene(const Scene& world, MapScene* scene);

}  // namespace viewseq::widgets

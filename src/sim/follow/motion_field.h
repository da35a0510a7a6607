#pragma once
/// \file motion_field.h
/// Motion vectors in the model's terms (motion/vectors.h decodes a renderer's into these).

#include "sim/planes.h"

#include <optional>

namespace inkplay::sim {

/// A motion field, in sites, y down: where each site's content is in another frame,
/// less where it is in this one.
struct Field {
    Plane dx, dy;
};

/// A frame's motion vectors: toward the previous frame (backward) or the next
/// (forward), and the other direction too where the renderer writes both.
struct FrameVectors {
    Field primary;
    bool forward = false;
    std::optional<Field> reverse;
};

} // namespace inkplay::sim

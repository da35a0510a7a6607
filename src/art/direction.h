#pragma once
/// \file direction.h
/// Art direction (docs/art-direction.md): the parameters a shot gives per site. A map
/// takes a parameter's value from a channel (lo at the channel's `from`, hi at its
/// `to`, clamped between); per-object values replace it inside Cryptomatte objects
/// and per-matte values inside mattes given as channels, each blended by its
/// coverage, so that the edges between objects stay soft. What the config says
/// (`map waterAmount, ctrl.R, 0.5, 4`; `object waterAmount, hero*, 3`; `matte
/// epsilonS, alpha2.A, 0.004`) becomes a Direction; each frame's channels and
/// Cryptomatte then resolve it to planes.

#include "art/cryptomatte.h"
#include "config/param_set.h"
#include "image/plane.h"
#include "sim/frame_pixels.h"

#include <map>
#include <string>
#include <vector>

namespace inkplay::art {

/// A channel of the input frames (sequence empty) or of a separate sequence.
struct ChannelRef {
    std::string sequence;  ///< a pattern (ctrl.#.exr); empty: the input frames
    std::string channel;   ///< a full name (ctrl.R), or its last parts (Z finds ViewLayer.Depth.Z)
    bool operator<(const ChannelRef& o) const
    {
        return std::tie(sequence, channel) < std::tie(o.sequence, o.channel);
    }
};

struct ParamMap {
    std::string param;  ///< the table's name: waterAmount
    ChannelRef source;
    float lo = 0, hi = 1;    ///< the parameter's values at from and at to
    float from = 0, to = 1;  ///< the channel's values that give lo and hi
};

struct Override {
    std::string param;    ///< a per-site parameter, or "paper"
    bool object = true;   ///< a Cryptomatte object name (wildcards); else a matte channel
    std::string name;     ///< the name pattern, or the channel (in the input frames)
    float value = 0;
    std::string paper;    ///< param "paper": the preset whose textures blend in
    std::string note;     ///< for describe(): where a paper's values come from, what it leaves
};

struct Direction {
    std::vector<ParamMap> maps;
    std::vector<Override> overrides;  ///< applied in this order, each over what came before
    std::string cryptomatte;          ///< the Cryptomatte the objects are named in
    bool empty() const { return maps.empty() && overrides.empty(); }
    bool uses_cryptomatte() const;
    /// The parameters directed, in the table's order.
    std::vector<std::string> params() const;
    /// The papers given inside objects and mattes, each once, in the order first given
    /// (a FramePixels' PaperLayer names one by its index here).
    std::vector<std::string> papers() const;
    /// The channels read, each once (input frames' first).
    std::vector<ChannelRef> channels() const;
    /// Memory a shot directed so holds per site: each directed parameter's plane in the
    /// simulation and in the frame read ahead, each channel read.
    /// A paper per object adds its four textures, its coverage in the frame read ahead
    /// and the shot's own paper kept apart.
    size_t bytes_per_site() const
    {
        const size_t papers = this->papers().size(), textures = papers ? 4 * (papers + 1) : 0;
        return (2 * params().size() + channels().size() + textures + papers) * sizeof(float);
    }
    /// One line per map and per override, for --check and the start-up report.
    std::vector<std::string> describe() const;
};

/// The Direction a parameter set gives (validated already by the table). A paper inside
/// objects or mattes brings its own per-site parameters (those its preset sets that
/// differ from the shot's) as overrides of the same objects, before every explicit one,
/// so that `object k2, hero*, 0.3` still wins over the paper's k2.
Direction direction_of(const config::ParamSet& params);

/// What one frame holds for a Direction: each ChannelRef's plane, its Cryptomatte.
struct FrameMattes {
    std::map<ChannelRef, image::Plane> channels;
    const CryptomatteHeader* cryptomatte = nullptr;
    std::vector<image::Plane> ranks;  ///< id, coverage, id, coverage ... (rank_channels)
};

/// Each directed parameter's value per site: its shot value (`params`), then its map,
/// then the overrides in order, v = lerp(v, value, coverage) (exact where the coverage
/// is 0 or 1, and a map exact at lo and hi: a constant map gives the plain value's bits).
/// Each paper override's coverage (clamped to 0 .. 1) comes as a PaperLayer, in order.
struct Resolved {
    std::map<std::string, image::Plane> values;
    std::vector<sim::PaperLayer> papers;
};
Resolved resolve(const Direction& direction, const config::ParamSet& params, const FrameMattes& frame, int width,
                 int height);

/// Hands each directed parameter's plane (by the table's name) to where the model
/// takes it: the stamp's water and glue amounts, the steps' SitePlanes, the paper
/// layers. A name the model does not take per site is an Error(usage) listing those
/// it does.
void give(Resolved resolved, sim::FramePixels& pixels);

/// The full name of `wanted` among a file's channels: itself, or the one channel whose
/// name ends in "." + wanted; an Error(input_corrupt) naming `file` otherwise.
std::string find_channel(const std::string& wanted, const std::vector<std::string>& channels,
                         const std::string& file);

/// The object patterns of `direction` that select nothing in `header`'s manifest.
std::vector<std::string> unmatched_objects(const Direction& direction, const CryptomatteHeader& header);

}  // namespace inkplay::art

#pragma once
/// \file checkpoint.h
/// The complete simulation state in one file (a run resumes from it with the same bits): every plane of every layer
/// as a float channel of a zip-compressed (lossless) EXR, with the position in the
/// shot, the parameters and a hash of the state, checked on load.

#include "sim/state.h"

#include <optional>
#include <string>

namespace inkplay::io {

struct CheckpointInfo {
    long long step = 0;          ///< steps completed
    int next_frame = 0;          ///< number of the frame the run continues with
    int steps_done = 0;          ///< steps of that frame already run (0: not deposited yet)
    std::string params;          ///< the parameters that shape the state, "key=value;..."
    std::string input;           ///< which input: the pattern and its first frame
    std::optional<int> last_written;  ///< the number of the last output frame written (durable) before it
};

/// Writes atomically; the file it replaces is kept as previous_checkpoint_name(path).
void write_checkpoint(const std::string& path, const sim::State& state, const CheckpointInfo& info);

/// Reads and verifies (the stored hash against the planes read). Throws
/// Error(input_corrupt) naming the file when it is not a valid checkpoint.
std::pair<sim::State, CheckpointInfo> read_checkpoint(const std::string& path);

/// A checkpoint read and verified, and the file it came from.
struct LoadedCheckpoint {
    std::string path;
    sim::State state;
    CheckpointInfo info;
};

/// The newest valid checkpoint of `path`, read: itself, else the previous one kept
/// beside it; nullopt when there is neither. `rejected` collects why a file was passed
/// over.
std::optional<LoadedCheckpoint> load_newest_checkpoint(const std::string& path, std::string& rejected);

std::string previous_checkpoint_name(const std::string& path);

/// XXH64 (OIIO's) of every plane's and mask's pixels, in a fixed order, with the step,
/// the layout and the carried world map, as hex.
std::string state_hash(const sim::State& state);

/// XXH64 of one plane's pixels (not its row padding), row by row, each row seeded with
/// the hash so far, from `seed`: state_hash's part for one plane.
unsigned long long plane_hash(const image::Plane& plane, unsigned long long seed);
unsigned long long plane_hash(const image::MaskPlane& plane, unsigned long long seed);

}  // namespace inkplay::io

#pragma once
/// \file cryptomatte.h
/// Cryptomatte (spec 1.1, Psyop 2015; docs/art-direction.md): a renderer stores, per
/// pixel, ranked pairs (object id, coverage) in layers `<type>00`, `<type>01` ... (two
/// pairs in each layer's r g b a), an object's id being the MurmurHash3_32 of its name
/// turned into a float, and names the objects in a manifest. A matte is the summed
/// coverage of the ranks whose id belongs to the objects asked for.

#include "image/plane.h"

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace inkplay::art {

/// MurmurHash3, x86 32-bit variant (Appleby, public domain), seed 0 as the spec has it.
std::uint32_t murmur3_32(std::string_view key, std::uint32_t seed = 0);

/// The spec's uint32_to_float32: the hash's bits as a float, its exponent moved off
/// 0 and 255 so that no id is a denormal, an infinity or a NaN.
float id_from_hash(std::uint32_t hash);

/// One Cryptomatte of a file's header: what `cryptomatte/<key>/...` says.
struct CryptomatteHeader {
    std::string name;                            ///< the layer's type name, e.g. "ViewLayer.CryptoObject"
    std::string hash, conversion;                ///< must be MurmurHash3_32, uint32_to_float32
    std::map<std::string, std::uint32_t> manifest;  ///< object name -> hash (empty: none stored)
};

/// Every Cryptomatte a header's attributes describe (attribute name -> string value),
/// checked: a missing name, another hash or conversion, a manifest that is not a JSON
/// object of 8-hex-digit strings, or one whose hash of a name is not MurmurHash3_32 of
/// it, throws Error(input_corrupt) naming `file` and the attribute.
std::vector<CryptomatteHeader> parse_cryptomattes(const std::vector<std::pair<std::string, std::string>>& attributes,
                                                  const std::string& file);

/// The one of `found` whose name is `wanted` or ends with "." + wanted (a renderer
/// prefixes the view layer: "CryptoObject" finds "ViewLayer.CryptoObject"); an
/// Error(input_corrupt) naming `file` and listing what there is otherwise.
const CryptomatteHeader& choose_cryptomatte(const std::vector<CryptomatteHeader>& found, const std::string& wanted,
                                            const std::string& file);

/// The channels holding `header`'s ranks among `channels` (a file's names): for rank
/// layer 00, 01 ... its r, g, b, a (either case), in rank order; at least one layer,
/// each complete, or Error(input_corrupt) naming `file`.
std::vector<std::string> rank_channels(const CryptomatteHeader& header, const std::vector<std::string>& channels,
                                       const std::string& file);

/// Shell-style wildcards: '*' any run of characters, '?' any one, the rest literal.
bool wildcard_match(std::string_view pattern, std::string_view name);

/// The ids `pattern` selects: the manifest's names it matches, or without a wildcard
/// the name itself (hashed: no manifest needed). `matched` says whether any name did
/// (for the warning about a pattern that selects nothing).
std::vector<float> ids_for(const CryptomatteHeader& header, const std::string& pattern, bool* matched);

/// The matte of `ids` from the rank planes (id, coverage, id, coverage ... as
/// rank_channels lists them): per site the sum of the coverages whose id is one of
/// them, clamped to [0, 1].
image::Plane matte(const std::vector<image::Plane>& ranks, const std::vector<float>& ids);

}  // namespace inkplay::art

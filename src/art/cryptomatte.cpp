#include "art/cryptomatte.h"

#include "common/error.h"

#include <OpenImageIO/hash.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cstring>

namespace inkplay::art {

using OIIO::Strutil::fmt::format;

std::uint32_t murmur3_32(std::string_view key, std::uint32_t seed)
{
    constexpr std::uint32_t c1 = 0xcc9e2d51, c2 = 0x1b873593;
    auto rotl = [](std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
    const auto* data = reinterpret_cast<const unsigned char*>(key.data());
    const size_t blocks = key.size() / 4;
    std::uint32_t h = seed;
    for (size_t i = 0; i < blocks; ++i) {
        std::uint32_t k;
        std::memcpy(&k, data + 4 * i, 4);  // (little-endian, as the reference reads it on x86)
        k *= c1;
        k = rotl(k, 15);
        k *= c2;
        h ^= k;
        h = rotl(h, 13);
        h = h * 5 + 0xe6546b64;
    }
    const unsigned char* tail = data + 4 * blocks;
    std::uint32_t k = 0;
    switch (key.size() & 3) {
    case 3: k ^= std::uint32_t(tail[2]) << 16; [[fallthrough]];
    case 2: k ^= std::uint32_t(tail[1]) << 8; [[fallthrough]];
    case 1:
        k ^= tail[0];
        k *= c1;
        k = rotl(k, 15);
        k *= c2;
        h ^= k;
    }
    h ^= std::uint32_t(key.size());
    return OIIO::murmur::fmix(h);
}

float id_from_hash(std::uint32_t hash)
{
    const std::uint32_t exponent = (hash >> 23) & 255;
    if (exponent == 0 || exponent == 255)
        hash ^= 1u << 23;
    float id;
    std::memcpy(&id, &hash, 4);
    return id;
}

namespace {

/// A JSON object whose values are strings ({"name": "6bb4880b", ...}), the only shape a
/// Cryptomatte manifest has; nullopt-like failure by a message.
class ManifestParser {
public:
    explicit ManifestParser(std::string_view text) : m_text(text) {}

    /// The pairs, or throws std::runtime_error saying where the text stops making sense.
    std::vector<std::pair<std::string, std::string>> parse()
    {
        std::vector<std::pair<std::string, std::string>> out;
        expect('{');
        if (peek() == '}') {
            ++m_at;
            return out;
        }
        for (;;) {
            std::string name = string();
            expect(':');
            std::string value = string();
            out.emplace_back(std::move(name), std::move(value));
            const char c = next();
            if (c == '}')
                break;
            if (c != ',')
                fail("',' or '}'");
        }
        if (peek() != '\0')
            fail("the end");
        return out;
    }

private:
    char peek()
    {
        while (m_at < m_text.size() && std::strchr(" \t\r\n", m_text[m_at]))
            ++m_at;
        return m_at < m_text.size() ? m_text[m_at] : '\0';
    }
    char next()
    {
        const char c = peek();
        if (c)
            ++m_at;
        return c;
    }
    void expect(char c)
    {
        if (next() != c)
            fail(std::string("'") + c + "'");
    }
    [[noreturn]] void fail(const std::string& wanted)
    {
        throw std::runtime_error(format("expected {} at character {}", wanted, m_at + 1));
    }
    std::string string()
    {
        expect('"');
        std::string s;
        while (m_at < m_text.size() && m_text[m_at] != '"') {
            char c = m_text[m_at++];
            if (c == '\\') {
                if (m_at >= m_text.size())
                    break;
                c = m_text[m_at++];
                switch (c) {
                case 'n': s += '\n'; break;
                case 't': s += '\t'; break;
                case 'r': s += '\r'; break;
                case 'b': s += '\b'; break;
                case 'f': s += '\f'; break;
                case 'u': s += unicode(); break;
                default: s += c;  // \" \\ \/
                }
            } else {
                s += c;
            }
        }
        if (m_at >= m_text.size())
            fail("the closing '\"'");
        ++m_at;
        return s;
    }
    /// \uXXXX as UTF-8 (the names are UTF-8; surrogate pairs combined).
    std::string unicode()
    {
        auto hex4 = [&] {
            if (m_at + 4 > m_text.size())
                fail("four hex digits");
            const std::string digits(m_text.substr(m_at, 4));
            m_at += 4;
            char* end = nullptr;
            const unsigned long v = std::strtoul(digits.c_str(), &end, 16);
            if (end != digits.c_str() + 4)
                fail("four hex digits");
            return std::uint32_t(v);
        };
        std::uint32_t cp = hex4();
        if (cp >= 0xD800 && cp < 0xDC00 && m_text.substr(m_at, 2) == "\\u") {
            m_at += 2;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (hex4() - 0xDC00);
        }
        std::string out;
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
        return out;
    }

    std::string_view m_text;
    size_t m_at = 0;
};

bool parse_hex8(const std::string& s, std::uint32_t& out)
{
    if (s.size() != 8 || !std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit((unsigned char)c); }))
        return false;
    out = std::uint32_t(std::strtoul(s.c_str(), nullptr, 16));
    return true;
}

}  // namespace

std::vector<CryptomatteHeader> parse_cryptomattes(const std::vector<std::pair<std::string, std::string>>& attributes,
                                                  const std::string& file)
{
    // cryptomatte/<key>/<field>, grouped by key in the order the keys first appear.
    std::vector<std::string> keys;
    std::map<std::string, std::map<std::string, std::string>> fields;
    for (const auto& [name, value] : attributes) {
        const auto parts = OIIO::Strutil::splits(name, "/");
        if (parts.size() != 3 || parts[0] != "cryptomatte")
            continue;
        if (!fields.count(parts[1]))
            keys.push_back(parts[1]);
        fields[parts[1]][parts[2]] = value;
    }
    std::vector<CryptomatteHeader> out;
    for (const std::string& key : keys) {
        const auto& f = fields[key];
        const std::string where = format("{}: cryptomatte/{}", file, key);
        auto field = [&](const char* name) -> std::string {
            auto it = f.find(name);
            if (it == f.end() || it->second.empty())
                throw Error(ErrorKind::input_corrupt, format("{}/{} is missing (Cryptomatte 1.1 needs name, hash "
                                                             "and conversion)", where, name));
            return it->second;
        };
        CryptomatteHeader h;
        h.name = field("name");
        h.hash = field("hash");
        h.conversion = field("conversion");
        if (h.hash != "MurmurHash3_32")
            throw Error(ErrorKind::input_corrupt,
                        format("{}/hash is '{}': only MurmurHash3_32 is defined by Cryptomatte 1.1", where, h.hash));
        if (h.conversion != "uint32_to_float32")
            throw Error(ErrorKind::input_corrupt, format("{}/conversion is '{}': only uint32_to_float32 is defined by "
                                                         "Cryptomatte 1.1", where, h.conversion));
        if (auto it = f.find("manifest"); it != f.end() && !it->second.empty()) {
            std::vector<std::pair<std::string, std::string>> pairs;
            try {
                pairs = ManifestParser(it->second).parse();
            } catch (const std::runtime_error& e) {
                throw Error(ErrorKind::input_corrupt, format("{}/manifest is not a JSON object of names: {}", where,
                                                             e.what()));
            }
            for (const auto& [object, hex] : pairs) {
                std::uint32_t hash = 0;
                if (!parse_hex8(hex, hash))
                    throw Error(ErrorKind::input_corrupt, format("{}/manifest: '{}' has the id '{}', not 8 hex digits",
                                                                 where, object, hex));
                if (hash != murmur3_32(object))
                    throw Error(ErrorKind::input_corrupt,
                                format("{}/manifest: '{}' has the id {} but MurmurHash3_32 of the name is {:08x}: the "
                                       "manifest does not match the names",
                                       where, object, hex, murmur3_32(object)));
                h.manifest[object] = hash;
            }
        }
        out.push_back(std::move(h));
    }
    return out;
}

const CryptomatteHeader& choose_cryptomatte(const std::vector<CryptomatteHeader>& found, const std::string& wanted,
                                            const std::string& file)
{
    for (const auto& h : found)
        if (h.name == wanted || OIIO::Strutil::ends_with(h.name, "." + wanted))
            return h;
    std::vector<std::string> names;
    for (const auto& h : found)
        names.push_back(h.name);
    throw Error(ErrorKind::input_corrupt,
                format("{}: no Cryptomatte named '{}' (cryptomatte): {}", file, wanted,
                       names.empty() ? std::string("the file has no cryptomatte/... metadata")
                                     : "it has " + OIIO::Strutil::join(names, ", ")));
}

std::vector<std::string> rank_channels(const CryptomatteHeader& header, const std::vector<std::string>& channels,
                                       const std::string& file)
{
    auto find = [&](const std::string& wanted) -> std::string {
        for (const std::string& c : channels)
            if (OIIO::Strutil::iequals(c, wanted))
                return c;
        return {};
    };
    std::vector<std::string> out;
    for (int layer = 0; layer < 100; ++layer) {
        const std::string base = format("{}{:02d}", header.name, layer);
        std::vector<std::string> four;
        for (const char* c : {"r", "g", "b", "a"})
            four.push_back(find(base + "." + c));
        const auto present = std::count_if(four.begin(), four.end(), [](const std::string& s) { return !s.empty(); });
        if (present == 0)
            break;
        if (present != 4)
            throw Error(ErrorKind::input_corrupt,
                        format("{}: the Cryptomatte layer {} lacks some of its r, g, b, a channels", file, base));
        out.insert(out.end(), four.begin(), four.end());
    }
    if (out.empty())
        throw Error(ErrorKind::input_corrupt, format("{}: the Cryptomatte '{}' is described in the header but its "
                                                     "layers ({}00.r ...) are not in the file",
                                                     file, header.name, header.name));
    return out;
}

bool wildcard_match(std::string_view pattern, std::string_view name)
{
    // Iterative, with one backtrack point for the last '*'.
    size_t p = 0, n = 0, star = std::string_view::npos, resume = 0;
    while (n < name.size()) {
        if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
            ++p, ++n;
        } else if (p < pattern.size() && pattern[p] == '*') {
            star = p++;
            resume = n;
        } else if (star != std::string_view::npos) {
            p = star + 1;
            n = ++resume;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*')
        ++p;
    return p == pattern.size();
}

std::vector<float> ids_for(const CryptomatteHeader& header, const std::string& pattern, bool* matched)
{
    std::vector<float> ids;
    for (const auto& [name, hash] : header.manifest)
        if (wildcard_match(pattern, name))
            ids.push_back(id_from_hash(hash));
    const bool listed = !ids.empty();
    if (!listed && pattern.find_first_of("*?") == std::string::npos)
        ids.push_back(id_from_hash(murmur3_32(pattern)));  // a plain name is its own id: no manifest needed
    if (matched)  // (without a manifest a plain name cannot be checked: taken as found)
        *matched = listed || (header.manifest.empty() && !ids.empty());
    return ids;
}

image::Plane matte(const std::vector<image::Plane>& ranks, const std::vector<float>& ids)
{
    if (ranks.empty())
        return {};
    image::Plane out(ranks[0].width(), ranks[0].height());
    for (size_t r = 0; r + 1 < ranks.size(); r += 2)
        for (int y = 0; y < out.height(); ++y) {
            const float* id = ranks[r].row(y);
            const float* coverage = ranks[r + 1].row(y);
            float* m = out.row(y);
            for (int x = 0; x < out.width(); ++x)
                if (std::find(ids.begin(), ids.end(), id[x]) != ids.end())
                    m[x] += coverage[x];
        }
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            out.at(x, y) = std::clamp(out.at(x, y), 0.f, 1.f);
    return out;
}

}  // namespace inkplay::art

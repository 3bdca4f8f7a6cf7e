#include "io/sequence.h"

#include "core/image.h"
#include "engine/stats_json.h"
#include "fs/input_file.h"
#include "util/format.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace otm {

namespace {

// One frame field at `i` of `s`: its length and padding, or 0 when none starts there
size_t field_at(const std::string& s, size_t i, int& padding)
{
    if (s[i] == '#' || s[i] == '@') {
        const char c = s[i];
        size_t j = i;
        while (j < s.size() && s[j] == c)
            ++j;
        const int n = int(j - i);
        padding = c == '#' ? (n == 1 ? 4 : n) : n;
        return j - i;
    }
    if (s[i] == '%') {
        size_t j = i + 1;
        int pad = 0;
        bool zero = false;
        if (j < s.size() && s[j] == '0')
            zero = true, ++j;
        while (j < s.size() && std::isdigit((unsigned char)s[j]))
            pad = pad * 10 + (s[j++] - '0');
        if (j < s.size() && s[j] == 'd' && (zero || pad == 0) && pad <= 16) {
            padding = pad;
            return j + 1 - i;
        }
    }
    return 0;
}

}  // namespace

std::optional<FramePattern> parse_frame_pattern(const std::string& path, const std::string& label)
{
    // Only the file name holds the field (a folder named "take#2" is not a pattern)
    const size_t name_at = path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1;
    std::optional<FramePattern> out;
    for (size_t i = name_at; i < path.size(); ++i) {
        int pad = 0;
        const size_t n = field_at(path, i, pad);
        if (!n)
            continue;
        if (out)
            throw Error((label.empty() ? "" : label + ": ") + path
                        + ": two frame fields in one name; expected one (%04d, #### or @@@@)");
        out = FramePattern{ path.substr(0, i), path.substr(i + n), pad, path };
        i += n - 1;
    }
    return out;
}

std::string frame_path(const FramePattern& p, int frame)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%0*d", p.padding, frame);
    return p.prefix + buf + p.suffix;
}

std::vector<int> parse_frame_list(const std::string& spec, const std::string& option)
{
    const std::string expected = "; expected frames such as 1001-1100, 1001-1100x2 or 1001,1005,1010-1020";
    // OIIO accepts a few forms its docs do not promise (trailing garbage); check the characters first
    const bool chars_ok = !spec.empty() && std::all_of(spec.begin(), spec.end(), [](char c) {
        return std::isdigit((unsigned char)c) || c == '-' || c == ',' || c == 'x' || c == 'y';
    });
    if (!chars_ok)
        throw Error(option + ": '" + spec + "' is not a frame list" + expected);
    // Before OIIO enumerates it: every frame within 32 bits, steps of at least 1, and the count
    // (from the ranges alone: 1-2000000000 is refused without building its list)
    static const std::regex piece(R"(^(-?\d+)(?:-(-?\d+)(?:([xy])(\d+))?)?$)");
    uint64_t count = 0;
    std::stringstream pieces(spec);
    for (std::string p; std::getline(pieces, p, ',');) {
        std::smatch m;
        if (!std::regex_match(p, m, piece))
            throw Error(option + ": '" + spec + "' is not a frame list" + expected);
        auto frame = [&](const std::string& t) {
            // At most 12 characters ("-" and 11 digits) fit a long long; longer is out of range anyway
            const long long v = t.size() > 12 ? LLONG_MAX : std::strtoll(t.c_str(), nullptr, 10);
            if (v < -2147483647LL || v > 2147483647LL)
                throw Error(option + ": '" + spec + "': frame " + t + " is out of range; expected -2147483647 <= frame <= 2147483647");
            return v;
        };
        const long long a = frame(m[1]), b = m[2].matched ? frame(m[2]) : a;
        long long step = 1;
        if (m[4].matched) {
            step = m[4].length() > 10 ? LLONG_MAX : std::strtoll(m[4].str().c_str(), nullptr, 10);
            if (step < 1)
                throw Error(option + ": '" + spec + "': step " + m[4].str() + " is out of range; expected a step >= 1");
        }
        const uint64_t span = uint64_t(a > b ? a - b : b - a);
        count += m[3].matched && m[3] == "y" ? span + 1 : span / uint64_t(step) + 1;
    }
    if (count > kMaxFrames)
        throw Error(option + ": '" + spec + "' has " + std::to_string(count) + " frames; expected at most "
                    + std::to_string(kMaxFrames));
    std::vector<int> frames;
    if (!OIIO::Filesystem::enumerate_sequence(spec, frames) || frames.empty())
        throw Error(option + ": '" + spec + "' is not a frame list" + expected);
    if (frames.size() > kMaxFrames)
        throw Error(option + ": '" + spec + "' has " + std::to_string(frames.size()) + " frames; expected at most "
                    + std::to_string(kMaxFrames));
    std::set<int> seen;
    for (int f : frames)
        if (!seen.insert(f).second)
            throw Error(option + ": '" + spec + "' lists frame " + std::to_string(f) + " twice" + expected);
    return frames;
}

std::vector<int> scan_frames(const FramePattern& p)
{
    const fs::path full(p.prefix + "#" + p.suffix);
    const fs::path dir = full.parent_path().empty() ? fs::path(".") : full.parent_path();
    const std::string name_prefix = fs::path(p.prefix + "#").filename().string();
    const std::string head = name_prefix.substr(0, name_prefix.size() - 1);
    std::vector<int> frames;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string();
        if (n.size() <= head.size() + p.suffix.size() || n.compare(0, head.size(), head) != 0
            || n.compare(n.size() - p.suffix.size(), p.suffix.size(), p.suffix) != 0)
            continue;
        const std::string digits = n.substr(head.size(), n.size() - head.size() - p.suffix.size());
        const size_t first = digits[0] == '-' ? 1 : 0;
        if (digits.size() <= first || digits.size() > 10
            || !std::all_of(digits.begin() + first, digits.end(), [](char c) { return std::isdigit((unsigned char)c); }))
            continue;
        const long long f = std::stoll(digits);
        if (f < -2147483647LL || f > 2147483647LL)
            continue;
        if (fs::path(frame_path(p, int(f))).filename() == n)  // the padding matches
            frames.push_back(int(f));
    }
    std::sort(frames.begin(), frames.end());
    return frames;
}

std::string frames_text(std::vector<int> frames)
{
    std::sort(frames.begin(), frames.end());
    std::string out;
    for (size_t i = 0; i < frames.size();) {
        size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1)
            ++j;
        if (!out.empty())
            out += ", ";
        out += std::to_string(frames[i]);
        if (j > i)
            out += "-" + std::to_string(frames[j]);
        i = j + 1;
    }
    return out;
}

std::optional<double> file_fps(const std::string& path)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        (void)OIIO::geterror();
        return std::nullopt;
    }
    const OIIO::ParamValue* p = in->spec().find_attribute("FramesPerSecond");
    std::optional<double> fps;
    if (p && p->type() == OIIO::TypeRational) {
        const int* r = static_cast<const int*>(p->data());
        if (r[1] != 0 && r[0] > 0)
            fps = double(r[0]) / double(r[1]);
    } else if (p && p->type() == OIIO::TypeFloat) {
        fps = double(p->get_float());
    }
    in->close();
    return fps;
}

std::vector<int> read_cut_list(const std::string& path)
{
    std::istringstream f(read_input_file(path, "--cuts", "a cut list (frame numbers)", kMaxCutListBytes));
    std::vector<int> cuts;
    std::string line;
    while (std::getline(f, line)) {
        line = line.substr(0, line.find('#'));
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream ss(line);
        std::string tok;
        while (ss >> tok) {
            size_t used = 0;
            long long v = 0;
            try {
                v = std::stoll(tok, &used);
            } catch (...) {
                used = 0;
            }
            if (used != tok.size() || v < -2147483647LL || v > 2147483647LL)
                throw Error("--cuts: " + path + ": '" + printable(tok) + "' is not a frame number; expected integers separated "
                            "by spaces, commas or new lines ('#' starts a comment)");
            cuts.push_back(int(v));
        }
    }
    return cuts;
}

}  // namespace otm

namespace otm {

nlohmann::ordered_json target_json(const temporal::Target& t)
{
    nlohmann::ordered_json j;
    j[temporal::kScaleStopsKey] = json_number(t.exposure);
    for (const AdaptiveValue& v : t.values.values()) {
        if (!v.curve && v.nodes.size() == 1) {
            j[v.key] = json_number(v.nodes[0]);
            continue;
        }
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (double n : v.nodes)
            a.push_back(json_number(n));
        j[v.key] = a;
    }
    return j;
}

double adaptive_number(const nlohmann::json& v, const std::string& key, const std::string& what)
{
    if (v.is_null())
        return temporal::kNaN;
    if (!v.is_number())
        throw Error(what + ": " + key + " is not a number, null or an array of them");
    const double x = v.get<double>();
    if (!(std::fabs(x) <= kMaxAdaptiveMagnitude))
        throw Error(what + ": " + key + ": " + fmt_num(x) + " is out of range; expected -"
                    + fmt_num(kMaxAdaptiveMagnitude) + " <= value <= " + fmt_num(kMaxAdaptiveMagnitude) + ", or null");
    return x;
}

temporal::Target target_from_json(const nlohmann::json& j, const std::string& what)
{
    temporal::Target t;
    if (!j.is_object())
        throw Error(what + ": expected an object of scale_stops and the operator's adaptive values");
    auto number = [&](const nlohmann::json& v, const std::string& k) { return adaptive_number(v, k, what); };
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& k = it.key();
        if (k == "exposure_stops")
            throw Error(what + ": exposure_stops: renamed " + std::string(temporal::kScaleStopsKey)
                        + " in version 2 of the shot files; expected " + temporal::kScaleStopsKey);
        if (k == temporal::kScaleStopsKey) {
            t.exposure = number(*it, k);
        } else if (it->is_array()) {
            std::vector<double> nodes;
            for (const nlohmann::json& n : *it)
                nodes.push_back(number(n, k));
            t.values.set_curve(k, std::move(nodes));
        } else {
            t.values.set(k, number(*it, k));
        }
    }
    return t;
}

}  // namespace otm

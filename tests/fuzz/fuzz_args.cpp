// libFuzzer target: the option parser (options/args.cpp, over OIIO ArgParse) and the option values'
// parsers. The input is argv, words separated by NUL bytes, parsed against a table with every
// operator option, valued and flag rows, and --flag=value; then every value is read as a number,
// an integer and a memory size, and every word as an output name for --depth. Any crash,
// sanitizer report or exception other than otm::Error is a finding.
#include "options/args.h"
#include "io/preflight.h"
#include "core/image.h"

#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const otm::OptionTable table = [] {
        otm::OptionTable t = otm::operator_options();
        t.push_back({ "-o", "OUT", "output" });
        t.push_back({ "--force", "", "a flag" });
        t.push_back({ "--max-memory", "SIZE", "a size" });
        t.push_back({ "--depth", "8|16|half|float", "a choice" });
        return t;
    }();
    std::vector<std::string> words(1, "apply");
    for (size_t i = 0; i < size && words.size() < 64; ++i) {
        if (data[i] == 0)
            words.emplace_back();
        else
            words.back() += char(data[i]);
    }
    std::vector<char*> argv = { const_cast<char*>("ocio-tonemap") };
    for (std::string& w : words)
        argv.push_back(w.data());
    try {
        otm::Args a(int(argv.size()), argv.data(), 2, table, "apply");
        for (const otm::OptionSpec& o : table) {
            if (!a.has(o.flag))
                continue;
            try {
                (void)a.num(o.flag);
            } catch (const otm::Error&) {
            }
            try {
                (void)a.integer(o.flag);
            } catch (const otm::Error&) {
            }
            (void)otm::parse_memory_size(*a.str(o.flag));
        }
        for (const std::string& p : a.positional)
            for (otm::PixelDepth d : { otm::PixelDepth::UInt8, otm::PixelDepth::UInt16, otm::PixelDepth::Half,
                                       otm::PixelDepth::Float })
                (void)otm::depth_problem(p, d);
    } catch (const otm::Error&) {
    }
    for (const std::string& w : words) {
        if (auto b = otm::parse_memory_size(w))
            (void)otm::format_size_option(*b);
        (void)otm::format_from_magic(reinterpret_cast<const unsigned char*>(w.data()), w.size());
    }
    return 0;
}

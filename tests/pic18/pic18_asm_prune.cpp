// SPDX-License-Identifier: MIT
// pic18_asm_prune: drops from SDCC's PIC18 assembly the code of static functions that nothing in the file references.
//
//   pic18_asm_prune <in.asm> <out.asm>
//
// SDCC 4.2's pic16 port emits an out-of-line copy of every static (and static inline) function, even when every call
// was inlined or there is none, and gplink has no section garbage collection: the copies took flash in every image
// (docs/pic18.md). SDCC puts each function in its own section, `S_<module>__<name> code`, whose label is `_<name>`.
// A section whose label appears nowhere else in the file outside comments (a `global` declaration is such a mention)
// cannot be reached: it is left out, and again until none is left (a dropped function may have been another's only caller).
// Writes the kept lines to out.asm and prints one `pruned <label>` line per dropped function. Exit status: 0 (written,
// possibly unchanged), 2 on an unreadable input or an unwritable output.
#include <cstddef>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

namespace {

struct Section {
    std::size_t begin = 0, end = 0;  // lines [begin, end)
    std::string label;               // _<name> for S_<module>__<name> code sections, else empty
    bool dropped = false;
};

bool ident_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// The line's text before its comment.
std::string code_part(const std::string& line) {
    const auto semi = line.find(';');
    return semi == std::string::npos ? line : line.substr(0, semi);
}

// Whether `label` occurs in `text` as a whole symbol.
bool mentions(const std::string& text, const std::string& label) {
    for (std::size_t at = text.find(label); at != std::string::npos; at = text.find(label, at + 1)) {
        const bool left_ok = at == 0 || !ident_char(text[at - 1]);
        const std::size_t after = at + label.size();
        const bool right_ok = after >= text.size() || !ident_char(text[after]);
        if (left_ok && right_ok) return true;
    }
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: pic18_asm_prune <in.asm> <out.asm>\n";
        return 2;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::cerr << argv[1] << ": cannot open\n";
        return 2;
    }
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);

    // A section starts at a line `<name> <kind>` (gpasm's relocatable sections) and ends where the next one starts or
    // at the statistics block or `end` that close SDCC's file.
    static const std::regex header(
        R"(^([A-Za-z_.$][\w.$]*)\s+(code|code_pack|udata|udata_acs|udata_ovr|udata_shr|idata|idata_acs)(\s.*)?$)");
    static const std::regex closing(R"(^(; Statistics:|\s+end\s*$))");
    std::vector<Section> sections;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::smatch m;
        const bool starts = std::regex_match(lines[i], m, header);
        if ((starts || std::regex_search(lines[i], closing)) && !sections.empty() && sections.back().end == 0)
            sections.back().end = i;
        if (starts) {
            Section s;
            s.begin = i;
            const std::string name = m[1].str();
            const auto sep = name.find("__");
            if (m[2].str() == "code" && name.rfind("S_", 0) == 0 && sep != std::string::npos)
                s.label = "_" + name.substr(sep + 2);
            sections.push_back(s);
        }
    }
    if (!sections.empty() && sections.back().end == 0) sections.back().end = lines.size();

    // Which section, if any, holds each line.
    std::vector<int> owner(lines.size(), -1);
    for (std::size_t k = 0; k < sections.size(); ++k)
        for (std::size_t i = sections[k].begin; i < sections[k].end; ++i) owner[i] = static_cast<int>(k);

    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t k = 0; k < sections.size(); ++k) {
            Section& s = sections[k];
            if (s.dropped || s.label.empty()) continue;
            bool used = false;
            for (std::size_t i = 0; i < lines.size() && !used; ++i) {
                if (owner[i] == static_cast<int>(k)) continue;
                if (owner[i] >= 0 && sections[static_cast<std::size_t>(owner[i])].dropped) continue;
                used = mentions(code_part(lines[i]), s.label);
            }
            if (!used) {
                s.dropped = true;
                changed = true;
                std::cout << "pruned " << s.label << "\n";
            }
        }
    }

    std::ofstream out(argv[2]);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (owner[i] >= 0 && sections[static_cast<std::size_t>(owner[i])].dropped) continue;
        out << lines[i] << "\n";
    }
    out.close();
    if (!out) {
        std::cerr << argv[2] << ": cannot write\n";
        return 2;
    }
    return 0;
}

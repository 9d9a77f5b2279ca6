// Timing diagrams from a Verilated run (app/spec_wave.hpp, docs/spec.md).
#include "app/spec_wave.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/options.hpp"
#include "rtl/bridge/axis_pins.hpp"

#ifndef MRCA_VENV_WAVEDROM
#define MRCA_VENV_WAVEDROM ""
#endif

namespace mrca::app::spec {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string wavedrom_binary() {
    std::error_code ec;
    if (const char* env = std::getenv("MRCA_WAVEDROM"); env != nullptr && *env != '\0') {
        const std::string w = env;  // a path, or a name on PATH
        return w.find('/') == std::string::npos || fs::exists(w, ec) ? w : "";
    }
    if (*MRCA_VENV_WAVEDROM != '\0' && fs::exists(MRCA_VENV_WAVEDROM, ec)) return MRCA_VENV_WAVEDROM;
    return "";
}

std::string with_section(const std::string& datasheet, const std::string& section) {
    const std::size_t timing = datasheet.find("\n## Timing\n");
    const std::size_t at = timing == std::string::npos ? timing : datasheet.find("\n## ", timing + 1);
    if (at == std::string::npos) return datasheet + "\n" + section;
    return datasheet.substr(0, at + 1) + section + datasheet.substr(at + 1);
}

namespace {

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// A hex word (most significant digit first) as TDATA bytes, byte 0 = TDATA[7:0].
void append_bytes(std::vector<uint8_t>& b, const std::string& hex) {
    for (std::size_t i = hex.size(); i >= 2; i -= 2) b.push_back(static_cast<uint8_t>(std::stoul(hex.substr(i - 2, 2), nullptr, 16)));
}

std::string hex_of(const std::vector<uint8_t>& b) {
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (std::size_t i = b.size(); i-- > 0;) {
        s += digits[b[i] >> 4];
        s += digits[b[i] & 15];
    }
    return s;
}

// The signal name of a joined channel's TDATA in its partner's group ("phase tdata").
std::string joined_name(const std::string& channel) { return channel.substr(channel.rfind('_') + 1) + " tdata"; }

// A TDATA word's label in a segment of `slots` cycles: as many low digits as
// fit (at least four; the vectors hold the whole word).
std::string short_hex(const std::string& hex, std::size_t slots, int hscale) {
    // a cycle is 40 px per hscale, a digit about 9 px, the ellipsis and margins 20 px
    const double px = 40.0 * static_cast<double>(slots) * hscale - 20.0;
    const std::size_t n = std::max<std::size_t>(2, static_cast<std::size_t>(px / 9.3));
    return hex.size() <= n ? hex : "\xe2\x80\xa6" + hex.substr(hex.size() - n);
}

// "18, 22x18, 18x2": a list of cycle counts with its runs folded.
std::string runs(const std::vector<long>& v) {
    std::string t;
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j < v.size() && v[j] == v[i]) ++j;
        t += (i ? ", " : "") + std::to_string(v[i]) + (j - i > 1 ? "\xc3\x97" + std::to_string(j - i) : "");
        i = j;
    }
    return t;
}

struct Scenario {
    const char* name;   // file name part
    const char* title;  // the diagram's
    unsigned beats;
    unsigned stall;  // output TREADY low for this many cycles once the first result is there
};

// Per cycle, the values on the pins before the rising edge that ends it.
struct Sample {
    bool s_valid = false, s_ready = false, s_last = false, m_valid = false, m_ready = false, m_last = false;
    int s_beat = -1, m_beat = -1;  // which beat TDATA shows (-1: none)
};

struct Run {
    std::vector<Sample> cycles;
    std::vector<long> accept, first, take;  // per beat: the cycle ending in the accepting edge, ...
    std::vector<std::vector<std::string>> in_hex;  // per beat, per input channel
    std::vector<std::string> out_hex;              // per beat as the RTL gave it
};

// Clocks one scenario through a fresh model: one idle cycle, then the beats
// back to back (TVALID held high until each is taken), the output TREADY low
// for `stall` cycles from the first result on.
Run simulate(rtl::AxisPins& pins, const WaveSet& set, const Scenario& sc, const std::string& what) {
    pins.reset(2);
    Run r;
    const std::size_t channels = set.in_hex.size();
    for (unsigned k = 0; k < sc.beats; ++k) {
        std::vector<std::string> words;
        for (std::size_t c = 0; c < channels; ++c) words.push_back(set.in_hex[c].at(k));
        r.in_hex.push_back(words);
    }
    unsigned next = 0, out = 0;
    long stall_from = -1;
    std::vector<uint8_t> data(pins.output_bytes());
    for (long c = 0; c < 4096; ++c) {
        Sample s;
        s.s_valid = c >= 1 && next < sc.beats;
        std::vector<uint8_t> in;
        if (s.s_valid)
            for (const std::string& w : r.in_hex[next]) append_bytes(in, w);
        pins.set_input(s.s_valid, in.data(), static_cast<uint16_t>(next), true);
        s.s_last = s.s_valid;
        s.s_beat = s.s_valid ? static_cast<int>(next) : -1;
        s.m_ready = !(stall_from >= 0 && c >= stall_from && c < stall_from + static_cast<long>(sc.stall));
        pins.set_output_ready(s.m_ready);
        s.s_ready = pins.input_ready();
        s.m_valid = pins.output_valid();
        if (s.m_valid) {
            uint16_t user = 0;
            bool last = false;
            pins.read_output(data.data(), user, last);
            const std::string hex = hex_of(data);
            s.m_last = last;
            s.m_beat = static_cast<int>(out);
            if (out >= sc.beats || user != out || !last)
                throw WaveMismatch(what + ": output beat " + std::to_string(out) + " with TUSER " +
                                   std::to_string(user) + ", TLAST " + std::to_string(last) + " (" +
                                   std::to_string(next) + " beats sent)");
            if (r.out_hex.size() == out) r.out_hex.push_back(hex);
            else if (r.out_hex[out] != hex)
                throw WaveMismatch(what + ": beat " + std::to_string(out) + "'s TDATA changed while stalled");
            if (hex != set.out_hex.at(out))
                throw WaveMismatch(what + ": beat " + std::to_string(out) + ": TDATA " + hex + ", the vectors expect " +
                                   set.out_hex[out]);
        }
        r.cycles.push_back(s);
        if (s.s_valid && s.s_ready) {
            r.accept.push_back(c);
            ++next;
        }
        if (s.m_valid && s.m_ready) {
            r.take.push_back(c);
            ++out;
        }
        pins.tick();
        if (pins.output_valid() && r.first.size() == out && out < sc.beats) {
            r.first.push_back(c);
            if (stall_from < 0) stall_from = c + 1;
        }
        if (out == sc.beats && c >= r.take.back() + 2) return r;
    }
    throw WaveMismatch(what + ": " + std::to_string(out) + " of " + std::to_string(sc.beats) +
                       " results in 4096 cycles");
}

// WaveDrom's wave string of one signal: '.' continues the previous value.
struct WaveText {
    std::string wave;
    std::vector<std::string> data;  // the whole words; labels() shortens them
    char last = 0;
    int last_beat = -2;
    void bit(bool v) {
        const char ch = v ? '1' : '0';
        wave += ch == last ? '.' : ch;
        last = ch;
        last_beat = -2;
    }
    void word(int beat, const std::string& label) {
        if (beat < 0) {
            wave += last == 'x' ? '.' : 'x';
            last = 'x';
        } else if (beat == last_beat) {
            wave += '.';
        } else {
            wave += '=';
            data.push_back(label);
            last = '=';
        }
        last_beat = beat;
    }
    // The words shortened to the length of their segments.
    std::vector<std::string> labels(int hscale) const {
        std::vector<std::string> out;
        for (std::size_t i = 0, k = 0; i < wave.size(); ++i) {
            if (wave[i] != '=') continue;
            std::size_t len = 1;
            while (i + len < wave.size() && wave[i + len] == '.') ++len;
            out.push_back(short_hex(data.at(k++), len, hscale));
        }
        return out;
    }
};

ordered_json signal(const std::string& name, const WaveText& w, int hscale) {
    ordered_json j;
    j["name"] = name;
    j["wave"] = w.wave;
    if (!w.data.empty()) j["data"] = w.labels(hscale);
    return j;
}

// A node string (upper case: WaveDrom does not print those): letter at each (slot, letter) position, '.' elsewhere.
std::string nodes(std::size_t slots, const std::vector<std::pair<long, char>>& at) {
    std::string n(slots, '.');
    for (const auto& [slot, ch] : at)
        if (slot >= 0 && static_cast<std::size_t>(slot) < slots) n[static_cast<std::size_t>(slot)] = ch;
    while (!n.empty() && n.back() == '.') n.pop_back();
    return n;
}

}  // namespace

void check_models(const golden::ControllerParams& params) {
    const std::pair<axis::Unit, const char*> models[] = {
        {axis::Unit::update_unit, "iterative"},      {axis::Unit::update_unit, "pipelined"},
        {axis::Unit::collision_unit, "iterative"},   {axis::Unit::collision_unit, "pipelined"},
        {axis::Unit::cordic_translate, "parallel"},  {axis::Unit::cordic_translate, "word_serial"},
        {axis::Unit::cordic_rotate, "parallel"},     {axis::Unit::cordic_rotate, "word_serial"},
        {axis::Unit::velocity_selector, "parallel"}, {axis::Unit::velocity_selector, "word_serial"}};
    for (const auto& [unit, micro] : models) {
        try {
            rtl::make_pins(unit, micro, params);
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--config: no Verilated model of these parameters for the timing diagrams (") +
                             e.what() + "); use --no-waves");
        }
    }
}

std::string timing_diagrams(const fs::path& out, const std::string& block, const std::vector<WaveVariant>& variants,
                            const std::vector<WaveSet>& sets, const golden::ControllerParams& params,
                            const std::string& wavedrom) {
    const bool selector = block == "velocity_selector";
    const fs::path dir = out / "blocks" / "wave";
    fs::create_directories(dir);
    // Test hook (regress/spec): claims one cycle more latency for this block,
    // so that the check below can be seen to refuse.
    const char* skew_env = std::getenv("MRCA_SPEC_TEST_LATENCY_SKEW");
    const long skew = skew_env != nullptr && block == skew_env ? 1 : 0;

    std::ostringstream md;
    md << "## Timing diagrams\n\n"
       << "Drawn by WaveDrom from a cycle-by-cycle run of the Verilated RTL (the models linked into mrca, built "
          "from `rtl/src/`) with this package's first vectors: per cycle `aclk`, and per channel TVALID, TREADY, "
          "TDATA (hex, as many of its last digits as fit; `x` while TVALID is low) and TLAST. The arrows mark the latency of "
          "the first beat and the II between the first two accepted beats, as measured in that run; `mrca spec` "
          "checks every measured latency and II against the timing table above (and every result against "
          "the vectors) and refuses to write the package if they differ. Scenarios: one transfer; back to back "
          "(three beats, TVALID held high, the output TREADY always high); back-pressure (three beats, a "
          "pipelined unit its latency plus three so that its stages fill; the output TREADY low for four cycles "
          "once the first result is there). Under back-pressure the first beat's latency is exact, the later "
          "beats' and the IIs at least the table's.\n\n";
    for (const WaveSet& s : sets)
        if (s.in_hex.size() > 1) {
            const axis::Interface& itf = axis::interface_of(s.unit);
            md << "In " << axis::to_string(s.unit) << ", `" << itf.inputs[1].name << "` joins `" << itf.inputs[0].name
               << "` (its `" << joined_name(itf.inputs[1].name)
               << "` is drawn in the " << itf.inputs[0].name << " group): the run drives both TVALIDs together, and `tready` is drawn "
                  "high when both TREADYs are (the beat transfers then).\n\n";
        }
    if (selector)
        md << "The selector's latency per beat is its own cycles plus one CORDIC latency per CORDIC call of "
              "the beat (`cordic_calls.hex`).\n\n";
    md << "| variant | scenario | beats | measured latency per beat | measured II | diagram |\n|---|---|---|---|---|---|\n";
    std::ostringstream figures;

    std::map<std::string, std::string> drawn;  // wave signals -> the variant that drew them
    for (const WaveVariant& v : variants) {
        const WaveSet& set = sets.at(v.set);
        std::unique_ptr<rtl::AxisPins> pins;
        try {
            pins = rtl::make_pins(set.unit, v.micro, params, v.per_stage, v.cd_stages);
        } catch (const std::invalid_argument& e) {
            if (v.per_stage != 1 || v.cd_stages != 6) {
                // The build Verilates 1 and 4 micro-rotations per stage and
                // 6 and 3 collision-unit stages; the testbench still checks
                // this variant, only its drawing is missing.
                md << "| " << v.name << " | - | - | - | - | no Verilated model in this build, no diagram |\n";
                continue;
            }
            throw UsageError(std::string("--config: no Verilated model of these parameters for the timing diagrams (") +
                             e.what() + "); use --no-waves");
        }
        const bool pipelined = !selector && v.ii == 1;
        const Scenario scenarios[] = {
            {"single", "one transfer", 1, 0},
            {"back_to_back", "back to back", 3, 0},
            // a pipelined unit needs more beats in flight than its stages to fill up and stall its input
            {"backpressure", "back-pressure", pipelined ? static_cast<unsigned>(v.latency) + 3 : 3u, 4}};
        const axis::Interface& itf = axis::interface_of(set.unit);
        figures << "### " << v.name << "\n\n";
        for (const Scenario& sc : scenarios) {
            const std::string what = "timing diagram " + block + " " + v.name + " " + sc.name;
            const Run r = simulate(*pins, set, sc, what);

            // The claims and the run, beat by beat.
            std::vector<long> lat, ii;
            for (unsigned k = 0; k < sc.beats; ++k) {
                lat.push_back(r.first.at(k) - r.accept.at(k));
                if (k > 0) ii.push_back(r.accept[k] - r.accept[k - 1]);
            }
            auto claimed = [&](unsigned k) {
                return (selector ? v.latency + static_cast<long>(set.calls.at(k)) * v.ii : v.latency) + skew;
            };
            for (unsigned k = 0; k < sc.beats; ++k) {
                const bool exact = sc.stall == 0 || k == 0;  // a stall may delay later beats
                if (exact ? lat[k] != claimed(k) : lat[k] < claimed(k))
                    throw WaveMismatch(what + ": beat " + std::to_string(k) + ": the Verilated run's latency is " +
                                       std::to_string(lat[k]) + " cycles, the datasheet's " +
                                       std::to_string(claimed(k)));
                if (k == 0) continue;
                if (selector) {
                    // one selection at a time: the next is accepted at the edge the result is taken
                    const bool ok = sc.stall == 0 ? r.accept[k] == r.take[k - 1] : r.accept[k] >= r.take[k - 1];
                    if (!ok)
                        throw WaveMismatch(what + ": beat " + std::to_string(k) + " accepted at cycle " +
                                           std::to_string(r.accept[k]) + ", the previous result taken at cycle " +
                                           std::to_string(r.take[k - 1]) + "; the datasheet says at the same edge");
                } else if (sc.stall == 0 ? ii[k - 1] != v.ii : ii[k - 1] < v.ii) {
                    throw WaveMismatch(what + ": beats " + std::to_string(k - 1) + " and " + std::to_string(k) +
                                       ": the Verilated run's II is " + std::to_string(ii[k - 1]) +
                                       " cycles, the datasheet's " + std::to_string(v.ii));
                }
            }

            // WaveJSON: slot c holds the values before the edge that ends it;
            // a transfer at that edge shows at the start of slot c + 1.
            const std::size_t slots = r.cycles.size();
            WaveText clk, sv, sr, sl, mv, mr, ml;
            std::vector<WaveText> sd(itf.inputs.size());
            WaveText md_;
            for (const Sample& s : r.cycles) {
                clk.wave += clk.wave.empty() ? 'p' : '.';
                sv.bit(s.s_valid);
                sr.bit(s.s_ready);
                for (std::size_t ch = 0; ch < sd.size(); ++ch)
                    sd[ch].word(s.s_beat, s.s_beat < 0 ? "" : r.in_hex[static_cast<std::size_t>(s.s_beat)][ch]);
                if (s.s_valid) sl.bit(s.s_last);
                else sl.word(-1, "");
                mv.bit(s.m_valid);
                mr.bit(s.m_ready);
                md_.word(s.m_beat, s.m_beat < 0 ? "" : r.out_hex[static_cast<std::size_t>(s.m_beat)]);
                if (s.m_valid) ml.bit(s.m_last);
                else ml.word(-1, "");
            }
            const bool two = sc.beats > 1;
            const int hscale = slots <= 48 ? 2 : 1;
            // One WaveDrom group per channel, named by its port prefix (short
            // signal names: WaveDrom clips long ones).
            ordered_json sig = ordered_json::array();
            sig.push_back(signal("aclk", clk, hscale));
            ordered_json in = ordered_json::array({itf.inputs[0].name});
            in.push_back(signal("tvalid", sv, hscale));
            in.push_back(signal("tready", sr, hscale));
            in.push_back(signal("tdata", sd[0], hscale));
            in.push_back(signal("tlast", sl, hscale));
            // rotate's phase channel joins it: TVALID and TREADY as above, in the same group
            for (std::size_t ch = 1; ch < sd.size(); ++ch)
                in.push_back(signal(joined_name(itf.inputs[ch].name), sd[ch], hscale));
            sig.push_back(in);
            // Annotation lanes: arrows from the accepting edge to the edge
            // after which the output TVALID is high, and between two accepting edges.
            sig.push_back({{"name", "latency"}, {"node", nodes(slots, {{r.accept[0] + 1, 'A'}, {r.first[0] + 1, 'B'}})}});
            if (two) sig.push_back({{"name", "II"}, {"node", nodes(slots, {{r.accept[0] + 1, 'C'}, {r.accept[1] + 1, 'D'}})}});
            ordered_json o = ordered_json::array({itf.outputs[0].name});
            o.push_back(signal("tvalid", mv, hscale));
            o.push_back(signal("tready", mr, hscale));
            o.push_back(signal("tdata", md_, hscale));
            o.push_back(signal("tlast", ml, hscale));
            sig.push_back(o);

            const std::string lat_text = runs(lat), ii_text = runs(ii);
            auto cycles = [](long n) { return std::to_string(n) + (n == 1 ? " cycle" : " cycles"); };
            ordered_json edges = ordered_json::array({"A<->B " + cycles(lat[0])});
            if (two) edges.push_back("C<->D " + cycles(ii[0]));
            std::string title = block + " " + v.name + ", " + sc.title + ": latency " + std::to_string(lat[0]);
            if (two) title += ", II " + std::to_string(ii[0]);
            title += " (measured)";

            const std::string key = sig.dump();
            const auto same = drawn.find(key);
            std::string image = "-";
            if (same == drawn.end()) {
                drawn[key] = v.name;
                ordered_json w;
                w["signal"] = sig;
                w["edge"] = edges;
                w["head"] = {{"text", title}, {"tick", 0}};
                w["foot"] = {{"text", "rising edges of aclk; TDATA: its last hex digits (the vectors hold the whole word)"}};
                w["config"] = {{"hscale", hscale}};
                // What the run measured, for the package's own tests (WaveDrom ignores it).
                w["mrca"] = {{"block", block},   {"variant", v.name}, {"scenario", sc.name},
                             {"beats", sc.beats}, {"latency", lat},    {"ii", ii},
                             {"accept_cycles", r.accept}, {"take_cycles", r.take}};
                const std::string stem = block + "_" + v.name + "_" + sc.name;
                const fs::path json_file = dir / (stem + ".json"), svg_file = dir / (stem + ".svg");
                {
                    std::ofstream f(json_file, std::ios::binary);
                    f << w.dump(1) << "\n";
                    if (!f) throw UsageError("--out: cannot write " + json_file.string());
                }
                const std::string cmd =
                    quoted(wavedrom) + " " + quoted(json_file.string()) + " " + quoted(svg_file.string()) + " > /dev/null 2>&1";
                if (std::system(cmd.c_str()) != 0 || !fs::exists(svg_file))
                    throw UsageError("--out: " + wavedrom + " could not render " + json_file.string());
                image = "[" + std::string(sc.name) + "](wave/" + stem + ".svg)";
                figures << "**" << sc.title << "**: latency " << lat_text << (ii.empty() ? "" : ", II " + ii_text)
                        << " (`wave/" << stem << ".json`)\n\n![" << title << "](wave/" << stem << ".svg)\n\n";
            } else {
                image = "as " + same->second;
                figures << "**" << sc.title << "**: the same waves as " << same->second << "'s.\n\n";
            }
            md << "| " << v.name << " | " << sc.title << " | " << sc.beats << " | " << lat_text << " | "
               << (ii_text.empty() ? "-" : ii_text) << " | " << image << " |\n";
        }
    }
    md << "\n" << figures.str();
    return md.str();
}

}  // namespace mrca::app::spec

// Fuzzing the robot description loader (issue 8): a bounded, seeded random harness over
// load_description_from_string() with random edits of the shipped config/robots/*.yaml: deleted
// keys, values swapped for other types, huge/tiny/non-finite numbers, unknown and duplicated
// keys, duplicated list entries, deep nesting, truncation, deleted/duplicated/swapped lines,
// random and non-UTF-8 bytes. Every case must either load a description that keeps the
// invariants description.hpp promises, or throw ConfigError (the one documented error type) with
// at least one line, each naming the source; nothing else may escape, nothing may crash.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "mtrf/robot_description/loader.hpp"
#include "test_paths.hpp"

namespace mtrf::robot {
namespace {

using testing::read_text;
using testing::source_path;

constexpr const char* kSource = "fuzz.yaml";
constexpr int kCasesPerKind = 500;  // per shipped file and mutation family (~1 s of CPU each)

struct Tally {
  int64_t cases = 0, loaded = 0, refused = 0;
};

// The invariants description.hpp states for a loaded description.
void expect_invariants(const Description& d, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_GT(d.rates.control_hz, 0);
  EXPECT_GT(d.rates.policy_hz, 0);
  EXPECT_GT(d.rates.status_hz, 0);
  EXPECT_EQ(d.rates.control_hz % d.rates.policy_hz, 0);
  EXPECT_LE(d.rates.status_hz, d.rates.control_hz);
  ASSERT_FALSE(d.buses.empty());
  ASSERT_FALSE(d.joints.empty());
  ASSERT_FALSE(d.action_groups.empty());
  EXPECT_LE(d.action_groups.size(), 32U);
  for (const BusSpec& b : d.buses) {
    EXPECT_FALSE(b.name.empty());
    EXPECT_GE(b.data_bitrate_bps, b.arbitration_bitrate_bps);
    EXPECT_GT(b.max_load, 0.0);
    EXPECT_LE(b.max_load, 1.0);
  }
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const Joint& j = d.joints[i];
    const Limits& l = j.limits;
    ASSERT_GE(j.bus_index, 0) << j.name;
    ASSERT_LT(j.bus_index, static_cast<int>(d.buses.size())) << j.name;
    ASSERT_GE(j.action_group_index, 0) << j.name;
    ASSERT_LT(j.action_group_index, static_cast<int>(d.action_groups.size())) << j.name;
    EXPECT_GE(j.node_id, 1);
    EXPECT_LE(j.node_id, 127);
    for (double v :
         {l.position_min_rad, l.position_max_rad, l.soft_margin_rad, l.velocity_rad_s,
          l.acceleration_rad_s2, l.jerk_rad_s3, l.torque_Nm, l.torque_rate_Nm_s,
          l.temperature_max_C, j.home_rad, j.gains.kp_Nm_per_rad, j.gains.kd_Nm_s_per_rad}) {
      EXPECT_TRUE(std::isfinite(v)) << j.name;
    }
    EXPECT_LT(l.position_min_rad, l.position_max_rad) << j.name;
    EXPECT_LT(2 * l.soft_margin_rad, l.position_max_rad - l.position_min_rad) << j.name;
    EXPECT_GE(j.home_rad, l.position_min_rad + l.soft_margin_rad) << j.name;
    EXPECT_LE(j.home_rad, l.position_max_rad - l.soft_margin_rad) << j.name;
    EXPECT_GT(j.gains.kp_Nm_per_rad, 0) << j.name;
    for (std::size_t k = 0; k < i; ++k) EXPECT_NE(d.joints[k].name, j.name);
  }
  for (std::size_t a = 0; a < 3; ++a) EXPECT_LT(d.workspace.min_m[a], d.workspace.max_m[a]);
  EXPECT_GT(d.watchdogs.action_safe_idle_ms, d.watchdogs.action_hold_ms);
}

// One case: loads or refuses as documented. Returns true when it loaded.
bool check_case(const std::string& text, Tally& t, const std::string& what) {
  ++t.cases;
  try {
    const Description d = load_description_from_string(text, kSource);
    ++t.loaded;
    expect_invariants(d, what);
    return true;
  } catch (const ConfigError& e) {
    ++t.refused;
    EXPECT_FALSE(e.errors().empty()) << what;
    for (const std::string& line : e.errors()) {
      EXPECT_EQ(line.rfind(kSource, 0), 0U) << what << ": the message names the file: " << line;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": undocumented exception: " << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": non-standard exception";
  }
  return false;
}

// Every node of a document (maps' values and sequences' items), depth first, with the map that
// holds it and its key (null key for sequence items and the root).
struct Site {
  YAML::Node parent;
  YAML::Node key;  // for a map entry
  std::size_t index = 0;
  bool in_map = false;
  YAML::Node node;
};

void collect(const YAML::Node& n, std::vector<Site>& out) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      out.push_back({n, it->first, 0, true, it->second});
      collect(it->second, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.push_back({n, YAML::Node(), i, false, n[i]});
      collect(n[i], out);
    }
  }
}

// Replacement values: other types, extreme and non-finite numbers, odd strings.
const std::vector<std::string>& replacements() {
  static const std::vector<std::string> r = {"abc",
                                             "~",
                                             "true",
                                             "[]",
                                             "{}",
                                             "[1, 2, 3]",
                                             "{x: 1}",
                                             "\"\"",
                                             "1e308",
                                             "1e309",
                                             "-1e999",
                                             ".nan",
                                             ".inf",
                                             "-.inf",
                                             "9223372036854775807",
                                             "9223372036854775808",
                                             "-9223372036854775809",
                                             "99999999999999999999999999",
                                             "0x7fffffff",
                                             "0o17",
                                             "1e-320",
                                             "0",
                                             "-0",
                                             "-1",
                                             "2147483648",
                                             "4294967296",
                                             "0.5",
                                             "!!binary aGVsbG8=",
                                             "&a 1",
                                             "[[[[1]]]]",
                                             "\"\\u0000\"",
                                             "\"\\xff\\xfe\"",
                                             "{a: {b: {c: {d: 1}}}}"};
  return r;
}

class LoaderFuzz : public ::testing::TestWithParam<const char*> {
 protected:
  std::string text_ = read_text(source_path(std::string("config/robots/") + GetParam()));
};

TEST_P(LoaderFuzz, TheShippedFileLoads) {
  Tally t;
  EXPECT_TRUE(check_case(text_, t, "unchanged"));
}

TEST_P(LoaderFuzz, RandomTreeEditsLoadValidOrAreRefusedWithReasons) {
  std::mt19937 rng(1234);
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const YAML::Node parsed = YAML::Load(text_);
  Tally t;
  for (int i = 0; i < kCasesPerKind; ++i) {
    YAML::Node root = YAML::Clone(parsed);
    std::vector<Site> sites;
    collect(root, sites);
    ASSERT_FALSE(sites.empty());
    const Site& s = sites[pick(sites.size())];
    std::string what;
    switch (pick(5)) {
      case 0:  // delete the key / the sequence item
        if (s.in_map) {
          what = "deleted key " + s.key.as<std::string>();
          YAML::Node(s.parent).remove(s.key);
        } else {
          what = "deleted item " + std::to_string(s.index);
          YAML::Node(s.parent).remove(s.index);
        }
        break;
      case 1:
      case 2: {  // swap the value for another type or an extreme number
        const std::string& r = replacements()[pick(replacements().size())];
        what = "value replaced by " + r;
        YAML::Node v = YAML::Load(r);
        if (s.in_map) {
          YAML::Node(s.parent)[s.key] = v;
        } else {
          YAML::Node(s.parent)[s.index] = v;
        }
        break;
      }
      case 3:  // unknown key or a duplicated list entry
        if (s.node.IsMap()) {
          what = "unknown key";
          YAML::Node(s.node)["fuzz_key"] = 1;
        } else if (!s.in_map) {
          what = "duplicated item";
          YAML::Node(s.parent).push_back(YAML::Clone(s.node));
        } else {
          what = "value nested in a map";
          YAML::Node wrapped;
          wrapped["value"] = YAML::Clone(s.node);
          YAML::Node(s.parent)[s.key] = wrapped;
        }
        break;
      default: {  // the value multiplied by a huge or tiny factor when it is a number
        double x = 0;
        if (s.node.IsScalar() && YAML::convert<double>::decode(s.node, x)) {
          const double factors[] = {1e300, -1e300, 1e-300, -1.0, 0.0, 1e15};
          const double y = x * factors[pick(6)];
          what = "number scaled to " + std::to_string(y);
          YAML::Node(s.node) = y;
        } else {
          what = "no-op";
        }
      }
    }
    YAML::Emitter out;
    out << root;
    check_case(out.c_str(), t, what);
  }
  std::printf("[ fuzz     ] %s tree edits: %lld cases, %lld loaded, %lld refused\n", GetParam(),
              static_cast<long long>(t.cases), static_cast<long long>(t.loaded),
              static_cast<long long>(t.refused));
  EXPECT_GT(t.refused, t.cases / 3) << "most edits break a rule the loader checks";
}

TEST_P(LoaderFuzz, RandomTextEditsAndNonUtf8BytesLoadValidOrAreRefusedWithReasons) {
  std::mt19937 rng(5678);
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  std::vector<std::size_t> line_starts{0};
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n') line_starts.push_back(i + 1);
  auto line = [&](std::size_t k) {
    const std::size_t b = line_starts[k];
    const std::size_t e = k + 1 < line_starts.size() ? line_starts[k + 1] : text_.size();
    return std::pair{b, e};
  };
  Tally t;
  for (int i = 0; i < kCasesPerKind; ++i) {
    std::string s = text_;
    std::string what;
    const std::size_t at = pick(s.size());
    switch (pick(6)) {
      case 0:
        what = "truncated at " + std::to_string(at);
        s.resize(at);
        break;
      case 1: {
        const auto [b, e] = line(pick(line_starts.size()));
        what = "deleted line at " + std::to_string(b);
        s.erase(b, e - b);
        break;
      }
      case 2: {
        const auto [b, e] = line(pick(line_starts.size()));
        what = "duplicated line at " + std::to_string(b);
        s.insert(b, text_.substr(b, e - b));
        break;
      }
      case 3: {  // non-UTF-8 and control bytes
        static const std::string bad[] = {
            "\xff",         "\xfe\xff", "\xc0\x80",         "\x80", std::string(1, '\0'),
            "\xed\xa0\x80", "\x1b[2J",  "\xf4\x90\x80\x80", "\t",   "\r"};
        const std::string& b = bad[pick(std::size(bad))];
        what = "bytes inserted at " + std::to_string(at);
        s.insert(at, b);
        break;
      }
      case 4:
        for (int k = 0, n = static_cast<int>(pick(8)) + 1; k < n; ++k)
          s[pick(s.size())] = static_cast<char>(pick(256));
        what = "random bytes";
        break;
      default: {
        const auto [b1, e1] = line(pick(line_starts.size()));
        const auto [b2, e2] = line(pick(line_starts.size()));
        what = "lines swapped";
        if (b1 < b2 && e1 <= b2) {
          s = text_.substr(0, b1) + text_.substr(b2, e2 - b2) + text_.substr(e1, b2 - e1) +
              text_.substr(b1, e1 - b1) + text_.substr(e2);
        }
      }
    }
    check_case(s, t, what);
  }
  std::printf("[ fuzz     ] %s text edits: %lld cases, %lld loaded, %lld refused\n", GetParam(),
              static_cast<long long>(t.cases), static_cast<long long>(t.loaded),
              static_cast<long long>(t.refused));
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, LoaderFuzz,
                         ::testing::Values("dhand_sawyer.yaml", "pincer_arm.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           return n.substr(0, n.find('.'));
                         });

// Nesting far deeper than any description, in every value position kind: refused with a reason
// (yaml-cpp's depth guard or the loader's type checks), without exhausting the stack, in bounded
// time.
TEST(LoaderFuzzDeep, DeepNestingIsRefusedQuicklyWithAReason) {
  const std::string base = read_text(source_path("config/robots/pincer_arm.yaml"));
  const std::string key = "  control_hz: 1000";
  const std::size_t at = base.find(key);
  ASSERT_NE(at, std::string::npos);
  Tally t;
  for (int depth : {10, 100, 1000, 1999, 2000, 2001, 5000, 100000}) {
    const std::string seqs = std::string(static_cast<std::size_t>(depth), '[') + "1" +
                             std::string(static_cast<std::size_t>(depth), ']');
    std::string maps;
    for (int k = 0; k < depth; ++k) maps += "{a: ";
    maps += "1" + std::string(static_cast<std::size_t>(depth), '}');
    std::string block = "\n";  // block-style nesting, indentation one space per level
    for (int k = 0; k < std::min(depth, 3000); ++k)
      block += std::string(static_cast<std::size_t>(k + 4), ' ') + "a:\n";
    block += std::string(static_cast<std::size_t>(std::min(depth, 3000) + 4), ' ') + "1";
    for (const std::string& v : {seqs, maps, block}) {
      std::string s = base;
      s.replace(at, key.size(), "  control_hz: " + v);
      const auto start = std::chrono::steady_clock::now();
      EXPECT_FALSE(check_case(s, t, "nested " + std::to_string(depth)));
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      EXPECT_LT(ms, 5000.0) << "depth " << depth;
    }
  }
  // The whole document as one deeply nested value.
  EXPECT_FALSE(check_case(std::string(200000, '['), t, "200000 open brackets"));
  EXPECT_FALSE(check_case(std::string(200000, '-') + " 1", t, "200000 dashes"));
  EXPECT_EQ(t.refused, t.cases);
}

}  // namespace
}  // namespace mtrf::robot

// Config errors name the file, the line and the full key.
#include <gtest/gtest.h>

#include "config/toml_reader.hpp"

using hsim::config::ConfigError;
using hsim::config::Document;
using hsim::config::Range;

namespace {
std::string error_of(const std::string& text, auto&& read) {
  try {
    Document d = Document::from_string(text, "test.toml");
    read(d);
    d.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TomlReader, OutOfRangeNamesFileLineAndKey) {
  const auto msg = error_of("[main_rotor]\nblades = 5\nradius_m = -1.0\n", [](const Document& d) {
    auto r = d.root().section("main_rotor");
    r.integer("blades", 2, 8);
    r.number("radius_m", Range::positive());
  });
  EXPECT_EQ(msg, "test.toml:3: main_rotor.radius_m: must be > 0 (got -1)");
}

TEST(TomlReader, MissingKeyAndWrongType) {
  EXPECT_EQ(error_of("[a]\nx = 1\n", [](const Document& d) { d.root().section("a").number("y"); }),
            "test.toml:1: a: missing required key 'a.y'");
  EXPECT_EQ(error_of("[a]\nx = \"fast\"\n", [](const Document& d) { d.root().section("a").number("x"); }),
            "test.toml:2: a.x: must be a number (got a string)");
}

TEST(TomlReader, UnknownKeyIsAnError) {
  const auto msg =
      error_of("[a]\nx = 1\nradius_mm = 2\n", [](const Document& d) { d.root().section("a").number("x"); });
  EXPECT_EQ(msg, "test.toml:3: a.radius_mm: unknown key (misspelt, or not used by this file kind)");
}

TEST(TomlReader, SyntaxErrorHasLine) {
  const auto msg = error_of("[a]\nx = = 1\n", [](const Document&) {});
  EXPECT_EQ(msg.rfind("test.toml:2: ", 0), 0u) << msg;
}

TEST(TomlReader, WhatTheFuzzerFoundIsAnErrorWithItsLine) {
  // tests/hal/fuzz/fuzz_toml_visual.cpp: inputs on which Debian's toml++ 3.3
  // asserts or reaches an unreachable point in its debug/clang builds; in
  // hsim's build each is a ConfigError naming the file and line.
  const auto none = [](const Document&) {};
  EXPECT_EQ(error_of(std::string("[a]\nx = 1\n\0\n", 12), none),
            "test.toml:3: contains a NUL byte (a TOML file is UTF-8 text)");
  EXPECT_EQ(error_of("[a]\n[# b]\n", none).rfind("test.toml:2: ", 0), 0u) << error_of("[a]\n[# b]\n", none);
  EXPECT_EQ(error_of("[a]\nx = 1 \xc3\xa9\n", none).rfind("test.toml:2: ", 0), 0u);  // U+00E9 between tokens
  EXPECT_EQ(error_of("\xc3\xa9[a]\n", none).rfind("test.toml:1: ", 0), 0u);
  EXPECT_EQ(error_of("\xef\xbb\xbf[a]\nx = 1\n", [](const Document& d) { (void)d.root().section("a").number("x"); }),
            "")
      << "a UTF-8 byte-order mark is allowed";
}

TEST(TomlReader, ArraysAndChoices) {
  Document d =
      Document::from_string("[g]\npos_m = [1.0, 2, 3.5]\nmode = \"b\"\n[[leg]]\nk = 1\n[[leg]]\nk = 2\n", "t.toml");
  auto g = d.root().section("g");
  EXPECT_EQ(g.numbers("pos_m", 3, 3), (std::vector<double>{1.0, 2.0, 3.5}));
  EXPECT_EQ(g.choice("mode", {"a", "b"}, "a"), "b");
  auto legs = d.root().array_of_tables("leg", 1);
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_EQ(legs[1].integer("k", 0, 9), 2);
  legs[0].integer("k", 0, 9);
  EXPECT_NO_THROW(d.finish());
  const auto msg = error_of("[[leg]]\nk = 1\n[[leg]]\nk = 20\n", [](const Document& doc) {
    for (auto& l : doc.root().array_of_tables("leg", 1)) l.integer("k", 0, 9);
  });
  EXPECT_EQ(msg, "test.toml:4: leg[1].k: must be in [0, 9] (got 20)");
}

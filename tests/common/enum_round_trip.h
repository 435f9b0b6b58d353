// The round trip every enum-name table must pass: each value's name reads back as that value, no two
// entries share a name, and each value has one listed name (aliases aside).
#pragma once

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "common/enum_names.h"

namespace alight::testing {

template <class E, std::size_t N>
void CheckRoundTrip(const std::array<common::EnumName<E>, N>& table) {
  std::set<std::string> names;
  for (const common::EnumName<E>& e : table) {
    INFO("name " << e.name);
    CHECK(names.insert(std::string(e.name)).second);
    REQUIRE(common::FromName(table, e.name).has_value());
    CHECK(*common::FromName(table, e.name) == e.value);
    if (!e.alias) CHECK(common::NameOf(table, e.value) == e.name);
    CHECK(common::NameOf(table, e.value) != "?");
    CHECK_FALSE(common::FromName(table, std::string(e.name) + "x").has_value());
  }
}

}  // namespace alight::testing

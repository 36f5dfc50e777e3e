#include <gtest/gtest.h>

#include "core/constants.hpp"
#include "core/units.hpp"

using namespace tidalfrag;

TEST(Units, ParsesTheSpecExamples) {
  EXPECT_DOUBLE_EQ(parse_quantity_as("3.5e8 m", dim::length), 3.5e8);
  EXPECT_DOUBLE_EQ(parse_quantity_as("0.5 M_sun", dim::mass), 0.5 * constants::M_sun);
  EXPECT_DOUBLE_EQ(parse_quantity_as("153000 d", dim::time), 153000 * 86400.0);
  EXPECT_NEAR(parse_quantity_as("35 deg", dim::angle), 35 * constants::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(parse_quantity_as("5.2 Pa", dim::pressure), 5.2);
  EXPECT_NEAR(parse_quantity_as("1 nT", dim::magnetic_field), 1e-9, 1e-24);
  EXPECT_DOUBLE_EQ(parse_quantity_as("10 km/s", dim::velocity), 1e4);
  EXPECT_DOUBLE_EQ(parse_quantity_as("1e10 m^-3", dim::number_density), 1e10);
  EXPECT_DOUBLE_EQ(parse_quantity_as("2000 kg/m^3", dim::density), 2000);
  EXPECT_DOUBLE_EQ(parse_quantity_as("0.001 W/m/K", dim::thermal_conductivity), 0.001);
  EXPECT_DOUBLE_EQ(parse_quantity_as("550 J/kg/K", dim::specific_heat), 550);
  EXPECT_DOUBLE_EQ(parse_quantity_as("1367 W/m^2", dim::flux), 1367);
  EXPECT_DOUBLE_EQ(parse_quantity_as("54000 J/mol", dim::molar_energy), 54000);
  EXPECT_DOUBLE_EQ(parse_quantity_as("1 g/cm^3", dim::density), 1000);
  EXPECT_DOUBLE_EQ(parse_quantity_as("2 AU", dim::length), 2 * constants::AU);
  EXPECT_DOUBLE_EQ(parse_quantity_as("1 Gyr", dim::time), constants::Gyr);
  EXPECT_DOUBLE_EQ(parse_quantity_as("3 kg m^-3", dim::density), 3);
}

TEST(Units, BareNumberIsSI) {
  EXPECT_DOUBLE_EQ(parse_quantity_as("3.5e8", dim::length), 3.5e8);
  EXPECT_DOUBLE_EQ(parse_quantity_as(" 42 ", dim::pressure), 42);
}

TEST(Units, WrongDimensionIsAnError) {
  EXPECT_THROW(parse_quantity_as("35 deg", dim::length), UnitError);
  EXPECT_THROW(parse_quantity_as("10 km/s", dim::length), UnitError);
  try {
    parse_quantity_as("5 kg", dim::length);
    FAIL();
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
  }
}

TEST(Units, UnknownUnitIsAnError) {
  try {
    parse_quantity_as("3 furlong", dim::length);
    FAIL();
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos);
  }
  EXPECT_THROW(parse_quantity("m"), UnitError);
  EXPECT_THROW(parse_quantity("3 m^"), UnitError);
}

TEST(Units, DimensionAlgebra) {
  EXPECT_EQ(dim::length / dim::time, dim::velocity);
  EXPECT_EQ(dim::mass / dim::length.pow(3), dim::density);
  EXPECT_EQ(dim::density.si_unit(), "kg/m^3");
}

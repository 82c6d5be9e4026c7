#pragma once
// Tests on the third-party robots of ../shared/robots: MARIONETTE_REQUIRE_SHARED_ROBOTS() lives
// in testsupport.hpp (skipped where the folder is absent, failed instead when CI=true).

#include "testsupport.hpp"

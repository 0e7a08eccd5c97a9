// A planted violation for the layering test's own check: a DEM header reaching into coupling/.
#pragma once
#include "coupling/feed_section.hpp"

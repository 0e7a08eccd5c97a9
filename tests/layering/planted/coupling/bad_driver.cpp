// A planted violation for the layering test's own check: coupling code reaching into app/.
#include "app/config/case.hpp"

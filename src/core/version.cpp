#include <munes/core/version.hpp>

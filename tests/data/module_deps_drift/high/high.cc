#include "engine/low/low.h"

// Placeholder: replaced by the readers.
#include "hbvp/io/map_reader.hpp"

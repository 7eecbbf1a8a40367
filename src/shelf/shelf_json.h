// shelf.json: the synthesised shelf in the schema of issue 8 (planks as axis-aligned boxes
// {id, orientation, width_axis, center, size}, constraints, items, avoid) plus the joints, so
// that `shelf-edit` and the web page can read it back.
#pragma once
#include <string>

#include "core/json_io.h"
#include "shelf/plank.h"

namespace fab::shelf {

Json shelf_to_json(const Shelf& s);
// Throws InputError(file, ...) on anything malformed or inconsistent.
Shelf shelf_from_json(const Json& j, const std::string& file);
Shelf read_shelf(const std::string& path);

}  // namespace fab::shelf

#pragma once
// Transitional: the CLI's names for app/outputs.h while the commands move to src/app.
#include "app/outputs.h"

namespace terrainfo::cli {
using app::AppendCsvText;
using app::PolygonalTable;
using app::ReadFileBytes;
using app::ReadPolygonalCsv;
using app::WriteCamerasJson;
using app::WritePolygonalCsv;
using app::WriteTextFile;
using app::WriteViewpointsCsv;
}  // namespace terrainfo::cli

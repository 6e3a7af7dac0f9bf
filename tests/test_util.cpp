#include "tests/test_util.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace terrainfo::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path p = fs::temp_directory_path() / ("terrainfo-test-" + std::to_string(rd()));
    std::error_code ec;
    if (fs::create_directory(p, ec)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void WriteRaster(const std::string& path, int width, int height, const std::vector<float>& values,
                 const std::array<double, 6>& geotransform, int epsg, bool has_nodata,
                 double nodata, const std::string& driver) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver.c_str());
  if (!drv) throw std::runtime_error("no GDAL driver " + driver);
  // Drivers without Create (AAIGrid) are written through a MEM dataset and CreateCopy.
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDataset* ds = mem->Create("", width, height, 1, GDT_Float32, nullptr);
  std::array<double, 6> gt = geotransform;
  ds->SetGeoTransform(gt.data());
  if (epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (has_nodata) band->SetNoDataValue(nodata);
  if (band->RasterIO(GF_Write, 0, 0, width, height, const_cast<float*>(values.data()), width,
                     height, GDT_Float32, 0, 0) != CE_None) {
    throw std::runtime_error("RasterIO failed");
  }
  GDALDataset* out = drv->CreateCopy(path.c_str(), ds, FALSE, nullptr, nullptr, nullptr);
  if (!out) throw std::runtime_error("cannot write " + path);
  GDALClose(out);
  GDALClose(ds);
}

void WriteRgbRaster(const std::string& path, int width, int height,
                    const std::function<std::array<uint8_t, 3>(int x, int y)>& colour,
                    const std::array<double, 6>& geotransform, int epsg) {
  GDALAllRegister();
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      path.c_str(), width, height, 3, GDT_Byte, nullptr);
  if (!ds) throw std::runtime_error("cannot create " + path);
  std::array<double, 6> gt = geotransform;
  ds->SetGeoTransform(gt.data());
  if (epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
  }
  std::vector<uint8_t> px(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int b = 0; b < 3; ++b) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x)
        px[static_cast<size_t>(y) * width + x] = colour(x, y)[static_cast<size_t>(b)];
    }
    if (ds->GetRasterBand(b + 1)->RasterIO(GF_Write, 0, 0, width, height, px.data(), width, height,
                                           GDT_Byte, 0, 0, nullptr) != CE_None) {
      throw std::runtime_error("RasterIO failed");
    }
  }
  GDALClose(ds);
}

Mesh SyntheticTerrain(int width, int height, double cell_m, double relief_m) {
  Mesh mesh;
  const int vw = width + 1, vh = height + 1;
  mesh.vertices.reserve(static_cast<size_t>(vw) * vh);
  for (int r = 0; r < vh; ++r) {
    for (int c = 0; c < vw; ++c) {
      const double x = c * cell_m, y = r * cell_m;
      const double u = static_cast<double>(c) / width, v = static_cast<double>(r) / height;
      const double z = relief_m * width * cell_m *
                       (0.25 * std::sin(6.0 * u) * std::cos(5.0 * v) +
                        0.08 * std::sin(23.0 * u + 3.0 * v) + 0.05 * std::cos(31.0 * v - 7.0 * u));
      mesh.vertices.push_back({static_cast<float>(x - 0.5 * width * cell_m),
                               static_cast<float>(y - 0.5 * height * cell_m),
                               static_cast<float>(z)});
    }
  }
  mesh.triangles.reserve(static_cast<size_t>(width) * height * 2);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const uint32_t sw = r * vw + c, se = sw + 1, nw = sw + vw, ne = nw + 1;
      mesh.triangles.push_back({nw, sw, se});
      mesh.triangles.push_back({nw, se, ne});
    }
  }
  return mesh;
}

std::vector<std::string> ListFiles(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

static std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliResult RunCli(const std::vector<std::string>& args) {
  const char* cli = std::getenv("TERRAINFO_CLI");
  if (!cli) throw std::runtime_error("TERRAINFO_CLI is not set (run the tests through ctest)");
  TempDir capture;
  const fs::path out_path = capture.path() / "stdout", err_path = capture.path() / "stderr";
  pid_t pid = fork();
  if (pid == 0) {
    std::FILE* o = std::freopen(out_path.c_str(), "w", stdout);
    std::FILE* e = std::freopen(err_path.c_str(), "w", stderr);
    if (!o || !e) _exit(127);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(cli));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(cli, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.stdout_text = ReadAll(out_path);
  r.stderr_text = ReadAll(err_path);
  return r;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

bool RequireTestDeps() {
  const char* v = std::getenv("TERRAINFO_REQUIRE_TEST_DEPS");
  return v && std::string(v) == "1";
}

}  // namespace terrainfo::test

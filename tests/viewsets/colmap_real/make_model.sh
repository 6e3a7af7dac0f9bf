#!/usr/bin/env bash
# Rebuilds model.tar.xz: a real COLMAP 3.8 reconstruction of 40 renders of the sample survey.
#   bash tests/viewsets/colmap_real/make_model.sh build/bin/terrainfo WORKDIR
# Needs Debian's colmap, openimageio-tools (oiiotool) and gdal-bin; not run by the build or tests.
# COLMAP's RANSAC is randomised, so a rebuild gives a slightly different model (and the counts
# asserted in tests/cli/colmap_real_test.cpp change with it).
set -euo pipefail
T=$(realpath "$1"); W=$2
HERE=$(cd "$(dirname "$0")" && pwd); SAMPLES=$HERE/../../../samples
mkdir -p "$W" && cd "$W"
export QT_QPA_PLATFORM=offscreen

# 1. A detailed texture (three octaves of colour noise, 4096²) draped over the sample DEM.
oiiotool --pattern noise:type=uniform:min=0:max=1:seed=1 48x48 3 --resize:filter=catmull-rom 4096x4096 --mulc 0.5 \
  --pattern noise:type=uniform:min=0:max=1:seed=2 256x256 3 --resize:filter=catmull-rom 4096x4096 --mulc 0.3 --add \
  --pattern noise:type=uniform:min=0:max=1:seed=3 1024x1024 3 --resize:filter=catmull-rom 4096x4096 --mulc 0.2 --add \
  --clamp:min=0:max=1 -d uint8 -o noise.png
gdal_translate -q -of GTiff -co COMPRESS=DEFLATE -a_srs EPSG:4269 \
  -a_ullr -84.41375 36.7329167 -84.0779167 36.44625 noise.png noise_ortho.tif
"$T" enhance --dem "$SAMPLES/jacksboro_fault_dem.tif" --texture noise_ortho.tif --views hemisphere:12 \
  --resolution 128 --mode multiply --opacity 0 --out textured -q   # opacity 0: the texture unchanged

# 2. Photos: the survey's flight lines 1 and 2 (40 cameras) rendered at 1024 × 683, as JPEG.
V=""; for l in 1 2; do for s in $(seq -w 1 20); do V="$V --view L${l}_0$s.JPG"; done; done
"$T" render --enhanced textured --views "colmap:$SAMPLES/helicopter_survey/colmap" $V --size 1024x1024 \
  --out renders -q
mkdir -p photos
for f in renders/render_*.png; do
  b=$(basename "$f" .png); oiiotool "$f" --ch R,G,B -d uint8 --attrib Compression jpeg:95 -o "photos/${b#render_}"
done

# 3. COLMAP on the CPU: SIFT, exhaustive matching, incremental mapping. The focal length is given
#    as a prior (995.56 px = 5833.33 × 1024 / 6000), as EXIF would; SIMPLE_RADIAL, one camera.
rm -f db.db
colmap feature_extractor --database_path db.db --image_path photos --ImageReader.camera_model SIMPLE_RADIAL \
  --ImageReader.single_camera 1 --ImageReader.camera_params "995.5555,512,341.5,0" \
  --SiftExtraction.use_gpu 0 --SiftExtraction.max_num_features 3000
colmap exhaustive_matcher --database_path db.db --SiftMatching.use_gpu 0
mkdir -p sparse
colmap mapper --database_path db.db --image_path photos --output_path sparse --Mapper.init_min_num_inliers 50 \
  --Mapper.init_min_tri_angle 4 --Mapper.ba_refine_principal_point 0
colmap model_analyzer --path sparse/0

# 4. The same model in two of model_converter's formats, packed.
mkdir -p pkg/colmap_txt pkg/bundler
colmap model_converter --input_path sparse/0 --output_path pkg/colmap_txt --output_type TXT
colmap model_converter --input_path sparse/0 --output_path pkg/bundler/bundle --output_type Bundler
tar -C pkg -cJf model.tar.xz colmap_txt bundler
echo "wrote $W/model.tar.xz"

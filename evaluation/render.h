// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Offscreen renders for `splinemesh compare`: Embree ray casting, one ray
// per pixel, flat shading by face normal (so that quantization steps and
// smoothing show, as in the paper's Figure 5) with a key and a fill light,
// PNG through libpng.
#ifndef SPLINEMESH_CONVERTER_RENDER_H_
#define SPLINEMESH_CONVERTER_RENDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first
};

// A perspective camera looking at the reference's bounding box towards its
// largest face, a little from above (along the up axis) and the side, so
// that renders of the same object line up.
struct Camera {
  double eye[3], target[3], up[3];
  double fov_degrees = 30;
};
// Up along the reference's UpAxis.
Camera CameraFor(const Mesh& reference);

// The axis a model stands on, as 2 * axis: 2 for +Y or 4 for +Z, the two
// conventions models come in. Its base is the area of the faces that face
// down that axis (within 25 degrees) on the bounding box's low side (within
// 2% of the extent), on an axis the model is not flat in (at least a tenth
// of its largest extent). +Z needs a base 3 times +Y's and 2% of the area;
// otherwise up is +Y, glTF's (a model on thin legs keeps it).
int UpAxis(const Mesh& mesh);

// With vertex_rgb (3 values in [0, 1] per vertex), the surface takes those
// colours, interpolated across each face, instead of its grey.
Result<Image> RenderMesh(const Mesh& mesh, const Camera& camera, int width, int height,
                         const std::vector<float>* vertex_rgb = nullptr);
// A colour map for errors: t in [0, 1] from dark blue through green and
// yellow to red (values outside are clamped), 3 values in [0, 1].
void HeatColor(double t, float rgb[3]);
// Writes `lines` (UTF-8) into the image's top left corner, dark on a
// translucent white box, through cairo (DejaVu Sans, 18 px): the codec,
// rate and errors of a render, which stay with the file.
Status DrawLabel(Image* image, const std::vector<std::string>& lines);
// Images of the same height next to each other, 4-pixel white gaps.
Image SideBySide(const std::vector<Image>& images);
Status WritePng(const std::string& path, const Image& image);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_RENDER_H_

// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// One tiny asset per rule: a valid asset gives no issue; each test breaks one
// thing and expects exactly the issue(s) of that rule at the expected location.
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "test_assets.h"
#include "validate.h"

namespace splinemesh::validator::test {
namespace {

ValidateOptions NoTimestamp() {
  ValidateOptions o;
  o.write_timestamp = false;
  return o;
}

using Codes = std::vector<std::string>;

const std::string kPrim = "/meshes/0/primitives/0";
const std::string kExt = kPrim + "/extensions/EXT_bspline_mesh_compression";

Json& Ext(Asset* a) { return a->gltf["meshes"][0]["primitives"][0]["extensions"][kExtensionName]; }
Json& Prim(Asset* a) { return a->gltf["meshes"][0]["primitives"][0]; }

// ----------------------------------------------------------------------------
// Valid assets.

TEST(ValidAsset, GltfWithDataUriHasNoIssues) {
  Asset a = MakeAsset(Icosahedron());
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{});
  EXPECT_FALSE(HasErrors(r));
  EXPECT_EQ(r.mime_type, "model/gltf+json");
  ASSERT_TRUE(r.has_info);
  EXPECT_EQ(r.info.version, "2.0");
  EXPECT_EQ(r.info.primitives_count, 1u);
  ASSERT_EQ(r.info.compressed_primitives.size(), 1u);
  const CompressedPrimitiveInfo& p = r.info.compressed_primitives[0];
  EXPECT_EQ(p.pointer, kPrim);
  EXPECT_TRUE(p.decoded);
  EXPECT_EQ(p.vertices, a.decoded.num_vertices());
  EXPECT_EQ(p.faces, 20u);
  EXPECT_EQ(p.stream_bytes, a.stream.size());
  EXPECT_EQ(p.stream_version, "1.0");
  EXPECT_EQ(p.mode, "tg");
  EXPECT_GT(p.bits_per_vertex, 0);
  EXPECT_FALSE(p.has_fallback);
  EXPECT_FALSE(p.sections.empty());
}

TEST(ValidAsset, GlbHasNoIssues) {
  Asset a = MakeAsset(Tetrahedron());
  ValidationReport r = ValidateGlb(a);
  EXPECT_EQ(Issues(r), Codes{});
  EXPECT_EQ(r.mime_type, "model/gltf-binary");
  ASSERT_EQ(r.info.compressed_primitives.size(), 1u);
  EXPECT_TRUE(r.info.compressed_primitives[0].decoded);
}

TEST(ValidAsset, OptionalExtensionWithFallbackHasNoIssues) {
  AssetOptions o;
  o.required = false;
  o.fallback = true;
  Asset a = MakeAsset(Icosahedron(), o);
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{});
  ASSERT_EQ(r.info.compressed_primitives.size(), 1u);
  EXPECT_TRUE(r.info.compressed_primitives[0].has_fallback);
}

TEST(ValidAsset, UnsignedByteAndIntIndicesAreValid) {
  for (int type : {5121, 5125}) {
    AssetOptions o;
    o.index_component_type = type;
    EXPECT_EQ(Issues(ValidateGltf(MakeAsset(Tetrahedron(), o))), Codes{}) << type;
  }
}

TEST(ValidAsset, ExternalBufferFileIsRead) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("splinemesh_validator_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Asset a = MakeAsset(Icosahedron());
  a.gltf["buffers"][0]["uri"] = "my%20mesh.bin";
  {
    std::ofstream bin(dir / "my mesh.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(a.bin.data()), std::streamsize(a.bin.size()));
    std::ofstream gltf(dir / "mesh.gltf", std::ios::binary);
    gltf << a.gltf.dump(1);
  }
  auto r = ValidateFile((dir / "mesh.gltf").string(), NoTimestamp());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(Issues(*r), Codes{});
  EXPECT_TRUE(r->info.compressed_primitives.at(0).decoded);

  fs::remove(dir / "my mesh.bin");
  r = ValidateFile((dir / "mesh.gltf").string(), NoTimestamp());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(Issues(*r), Codes{"IO_ERROR@/buffers/0/uri"});
  fs::remove_all(dir);
}

TEST(ValidateFile, MissingFileIsAnIoErrorStatus) {
  auto r = ValidateFile("/nonexistent/dir/x.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
}

// ----------------------------------------------------------------------------
// Declarations.

TEST(Declarations, UndeclaredExtension) {
  AssetOptions o;
  o.required = false;
  o.fallback = true;
  Asset a = MakeAsset(Tetrahedron(), o);
  a.gltf.erase("extensionsUsed");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_UNDECLARED_EXTENSION@" + kExt});
}

TEST(Declarations, NotRequiredWithoutFallback) {
  AssetOptions o;
  o.required = false;
  Asset a = MakeAsset(Tetrahedron(), o);
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"EXT_BSPLINE_NOT_REQUIRED@"});
  EXPECT_NE(r.messages.at(0).message.find("Accessor 0"), std::string::npos) << r.messages[0].message;

  a.gltf["extensionsUsed"].push_back("KHR_materials_unlit");
  a.gltf["extensionsRequired"] = {"KHR_materials_unlit"};
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_NOT_REQUIRED@/extensionsRequired"});
}

TEST(Declarations, UnusedExtension) {
  AssetOptions o;
  o.required = false;
  Asset a = MakeAsset(Tetrahedron(), o);
  Prim(&a).erase("extensions");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_UNUSED_EXTENSION@/extensionsUsed/0"});
}

TEST(Declarations, RequiredAccessorsMustNotHaveBufferViews) {
  AssetOptions o;
  o.fallback = true;  // and required
  Asset a = MakeAsset(Tetrahedron(), o);
  EXPECT_EQ(Issues(ValidateGltf(a)), (Codes{"EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA@/accessors/0/bufferView",
                                            "EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA@/accessors/1/bufferView"}));
}

TEST(Declarations, RequiredAccessorsMustNotHaveSparseOrByteOffset) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["byteOffset"] = 0;
  a.gltf["accessors"][1]["sparse"] = {{"count", 1}};
  EXPECT_EQ(Issues(ValidateGltf(a)), (Codes{"EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA@/accessors/0/byteOffset",
                                            "EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA@/accessors/1/sparse"}));
}

// ----------------------------------------------------------------------------
// The extension object.

TEST(ExtensionObject, NotAnObject) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a) = 5;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_EXTENSION_OBJECT@" + kExt});
}

TEST(ExtensionObject, MissingBufferView) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a).erase("bufferView");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_MISSING_BUFFER_VIEW@" + kExt});
}

TEST(ExtensionObject, InvalidBufferView) {
  for (Json bad : {Json(7), Json(-1), Json(1.5), Json("0")}) {
    Asset a = MakeAsset(Tetrahedron());
    Ext(&a)["bufferView"] = bad;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_BUFFER_VIEW@" + kExt + "/bufferView"}) << bad;
  }
}

TEST(ExtensionObject, BufferViewWithByteStride) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["bufferViews"][0]["byteStride"] = 4;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_BUFFER_VIEW_BYTE_STRIDE@" + kExt + "/bufferView"});
}

TEST(ExtensionObject, BufferViewWithTargetIsAWarning) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["bufferViews"][0]["target"] = 34962;
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"EXT_BSPLINE_BUFFER_VIEW_TARGET@" + kExt + "/bufferView"});
  EXPECT_FALSE(HasErrors(r));
}

TEST(ExtensionObject, MissingAttributes) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a).erase("attributes");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_MISSING_ATTRIBUTES@" + kExt});
}

TEST(ExtensionObject, AttributesNotAnObject) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["attributes"] = Json::array({0});
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_ATTRIBUTES@" + kExt + "/attributes"});
}

TEST(ExtensionObject, AttributesWithoutPosition) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["attributes"] = Json::object();
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_MISSING_POSITION@" + kExt + "/attributes"});
}

TEST(ExtensionObject, PositionIdMustBeZero) {
  for (Json bad : {Json(1), Json(-1), Json("0")}) {
    Asset a = MakeAsset(Tetrahedron());
    Ext(&a)["attributes"]["POSITION"] = bad;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_ATTRIBUTE_ID@" + kExt + "/attributes/POSITION"})
        << bad;
  }
}

TEST(ExtensionObject, OtherAttributesAreNotInVersion1Streams) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["attributes"]["NORMAL"] = 1;
  Ext(&a)["attributes"]["a/b"] = 2;  // pointer escaping
  EXPECT_EQ(Issues(ValidateGltf(a)), (Codes{"EXT_BSPLINE_ATTRIBUTE_NOT_IN_STREAM@" + kExt + "/attributes/NORMAL",
                                            "EXT_BSPLINE_ATTRIBUTE_NOT_IN_STREAM@" + kExt + "/attributes/a~1b"}));
}

TEST(StreamAttributes, NamedAttributesAreChecked) {
  Asset a = AttributeAsset();
  // The texture coordinates are in the stream but not named: a warning only.
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_ATTRIBUTE_UNREFERENCED@" + kExt + "/attributes"});
  // An id the stream does not have, and one named twice.
  Asset b = AttributeAsset();
  Ext(&b)["attributes"]["TEXCOORD_0"] = 3;
  Ext(&b)["attributes"]["_OTHER"] = 1;
  const Codes issues = Issues(ValidateGltf(b));
  EXPECT_NE(std::find(issues.begin(), issues.end(), "EXT_BSPLINE_ATTRIBUTE_NOT_IN_STREAM@" + kExt + "/attributes/TEXCOORD_0"),
            issues.end());
  EXPECT_NE(std::find(issues.begin(), issues.end(), "EXT_BSPLINE_DUPLICATE_ATTRIBUTE_ID@" + kExt + "/attributes/_OTHER"),
            issues.end());
}

TEST(StreamAttributes, AccessorMustDescribeTheStreamAttribute) {
  Asset a = AttributeAsset();
  a.gltf["accessors"][2]["type"] = "VEC2";
  const Codes issues = Issues(ValidateGltf(a));
  EXPECT_NE(std::find(issues.begin(), issues.end(),
                      "EXT_BSPLINE_ATTRIBUTE_ACCESSOR_MISMATCH@/meshes/0/primitives/0/attributes/NORMAL"),
            issues.end());
  // Declared bounds must be the decoded ones.
  Asset b = AttributeAsset();
  b.gltf["accessors"][2]["min"] = Json::array({0.0, 0.0, 0.5});
  b.gltf["accessors"][2]["max"] = Json::array({0.0, 0.0, 1.0});
  const Codes bounds = Issues(ValidateGltf(b));
  EXPECT_NE(std::find(bounds.begin(), bounds.end(), "EXT_BSPLINE_ATTRIBUTE_BOUNDS_MISMATCH@/accessors/2/min/2"),
            bounds.end());
  // With the extension required, the stream's attribute accessors have no data.
  Asset c = AttributeAsset();
  c.gltf["accessors"][2]["bufferView"] = 1;
  const Codes data = Issues(ValidateGltf(c));
  EXPECT_NE(std::find(data.begin(), data.end(), "EXT_BSPLINE_REQUIRED_ACCESSOR_HAS_DATA@/accessors/2/bufferView"),
            data.end());
}

TEST(StreamAttributes, TargetsMustMatchThePrimitive) {
  Asset a = AttributeAsset();
  Ext(&a)["targets"] = Json::array({Json::object({{"POSITION", 2}})});  // the primitive has no targets
  const Codes issues = Issues(ValidateGltf(a));
  EXPECT_NE(std::find(issues.begin(), issues.end(), "EXT_BSPLINE_INVALID_TARGETS@" + kExt + "/targets"), issues.end());
}

TEST(ExtensionObject, ModeMustBeAString) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["mode"] = 3;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_MODE@" + kExt + "/mode"});
}

TEST(ExtensionObject, UnknownModeIsInformation) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["mode"] = "voxels";
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"EXT_BSPLINE_UNKNOWN_MODE@" + kExt + "/mode"});
  EXPECT_EQ(r.num_infos, 1);
  EXPECT_FALSE(HasErrors(r));
  EXPECT_NE(r.messages[0].message.find("'tg'"), std::string::npos) << r.messages[0].message;
}

TEST(ExtensionObject, ModeDifferentFromTheStreamIsAWarning) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a)["mode"] = "bspline";
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"EXT_BSPLINE_MODE_MISMATCH@" + kExt + "/mode"});
  EXPECT_FALSE(HasErrors(r));
}

AssetOptions BsplineAsset() {
  AssetOptions o;
  o.codec.mode = GeometryMode::kBspline;
  o.codec.patches = 4;
  o.codec.grid = 6;
  o.codec.layers = 3;
  return o;
}

TEST(Layers, BsplineStreamWithItsLayersIsValid) {
  const AssetOptions o = BsplineAsset();
  Asset a = MakeAsset(Grid(20, 20), o);
  auto enc = Encode(Grid(20, 20), o.codec);
  ASSERT_TRUE(enc.ok());
  Ext(&a)["mode"] = "bspline";
  Ext(&a)["layers"] = enc->layer_prefix;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
}

TEST(Layers, MissingLayersIsAWarning) {
  Asset a = MakeAsset(Grid(20, 20), BsplineAsset());
  Ext(&a)["mode"] = "bspline";
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_LAYERS_MISSING@" + kExt});
}

TEST(Layers, BadLayersAreErrors) {
  const AssetOptions o = BsplineAsset();
  auto enc = Encode(Grid(20, 20), o.codec);
  ASSERT_TRUE(enc.ok());
  for (Json bad : {Json("x"), Json::array(), Json({5, 3}), Json({1, 2})}) {
    Asset a = MakeAsset(Grid(20, 20), o);
    Ext(&a)["mode"] = "bspline";
    Ext(&a)["layers"] = bad;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_LAYERS@" + kExt + "/layers"}) << bad.dump();
  }
  // Right count and end, but a first layer boundary that is not one.
  std::vector<size_t> ends = enc->layer_prefix;
  ends[0] -= 1;
  Asset a = MakeAsset(Grid(20, 20), o);
  Ext(&a)["mode"] = "bspline";
  Ext(&a)["layers"] = ends;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_LAYER_PREFIX_INVALID@" + kExt + "/layers/0"});
}

// Refinement layers (streams 1.2 and 1.3) are layers too: the extension lists them
// after the control layers, and each of their prefixes must decode.
TEST(Layers, RefinementLayersAreListedAndChecked) {
  AssetOptions o = BsplineAsset();
  o.codec.refine_step = 0.01;
  o.codec.refine_splits = 2;
  o.codec.control_bytes = 200;
  auto enc = Encode(Grid(20, 20), o.codec);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_EQ(enc->stats.bspline.refine_layers, 3u);
  const size_t control_layers = enc->stats.bspline.layer_bytes.size();  // 3, less any the encoder merged
  ASSERT_EQ(enc->layer_prefix.size(), control_layers + 3);
  ASSERT_GE(control_layers, 2u);
  {
    Asset a = MakeAsset(Grid(20, 20), o);
    Ext(&a)["mode"] = "bspline";
    Ext(&a)["layers"] = enc->layer_prefix;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
  }
  {
    // Only the control layers: the count does not match the stream's.
    Asset a = MakeAsset(Grid(20, 20), o);
    Ext(&a)["mode"] = "bspline";
    std::vector<size_t> control(enc->layer_prefix.begin(), enc->layer_prefix.begin() + std::ptrdiff_t(control_layers));
    control.push_back(enc->layer_prefix.back());
    Ext(&a)["layers"] = control;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INVALID_LAYERS@" + kExt + "/layers"});
  }
  {
    // A refinement layer boundary one byte early decodes the layer before.
    Asset a = MakeAsset(Grid(20, 20), o);
    Ext(&a)["mode"] = "bspline";
    std::vector<size_t> ends = enc->layer_prefix;
    const size_t second_refinement = control_layers + 1;
    ends[second_refinement] -= 1;
    Ext(&a)["layers"] = ends;
    EXPECT_EQ(Issues(ValidateGltf(a)),
              Codes{"EXT_BSPLINE_LAYER_PREFIX_INVALID@" + kExt + "/layers/" + std::to_string(second_refinement)});
  }
}

TEST(ExtensionObject, ModeIsOptional) {
  Asset a = MakeAsset(Tetrahedron());
  Ext(&a).erase("mode");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
}

// ----------------------------------------------------------------------------
// The primitive.

TEST(Primitive, ModeMustBeTriangles) {
  for (Json bad : {Json(1), Json(5), Json("4")}) {
    Asset a = MakeAsset(Tetrahedron());
    Prim(&a)["mode"] = bad;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_PRIMITIVE_NOT_TRIANGLES@" + kPrim + "/mode"}) << bad;
  }
  Asset a = MakeAsset(Tetrahedron());
  Prim(&a).erase("mode");  // the default is TRIANGLES
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
}

// Points (mode 0): a stream without faces and a primitive without indices.
TEST(Primitive, PointsHaveNoIndicesAndTheirStreamNoFaces) {
  Mesh points;
  for (int i = 0; i < 20; ++i) points.positions.insert(points.positions.end(), {float(i), float(i * i % 7), 0.5f * float(i % 3)});
  AssetOptions no_normals;
  no_normals.normals = false;
  Asset a = MakeAsset(points, no_normals);
  ASSERT_EQ(a.decoded.num_faces(), 0u);
  Prim(&a)["mode"] = 0;
  Prim(&a).erase("indices");
  a.gltf["accessors"].erase(1);
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
  // With indices, or with a stream of triangles, it is wrong.
  Asset b = MakeAsset(Tetrahedron());
  Prim(&b)["mode"] = 0;
  EXPECT_EQ(Issues(ValidateGltf(b)),
            (Codes{"EXT_BSPLINE_POINTS_WITH_FACES@" + kPrim + "/extensions/EXT_bspline_mesh_compression/bufferView",
                   "EXT_BSPLINE_POINTS_WITH_INDICES@" + kPrim + "/indices"}));
}

TEST(Primitive, MissingIndices) {
  Asset a = MakeAsset(Tetrahedron());
  Prim(&a).erase("indices");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_MISSING_INDICES@" + kPrim});
}

TEST(Primitive, MissingPositionAccessor) {
  Asset a = MakeAsset(Tetrahedron());
  Prim(&a)["attributes"].erase("POSITION");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_MISSING_POSITION_ACCESSOR@" + kPrim + "/attributes"});
}

TEST(Primitive, UnresolvedAccessorReferences) {
  Asset a = MakeAsset(Tetrahedron());
  Prim(&a)["indices"] = 99;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"UNRESOLVED_REFERENCE@" + kPrim + "/indices"});
  a = MakeAsset(Tetrahedron());
  Prim(&a)["attributes"]["NORMAL"] = "2";
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"INVALID_INDEX@" + kPrim + "/attributes/NORMAL"});
}

// ----------------------------------------------------------------------------
// The stream.

TEST(Stream, CorruptStreamReportsStatus) {
  Asset a = MakeAsset(Tetrahedron());
  a.bin[a.stream_offset] ^= 0xFF;  // the magic
  ValidationReport r = ValidateGltf(a);
  ASSERT_EQ(Issues(r), Codes{"EXT_BSPLINE_STREAM_DECODE_FAILED@" + kExt + "/bufferView"});
  EXPECT_NE(r.messages[0].message.find("CORRUPT"), std::string::npos) << r.messages[0].message;
  EXPECT_NE(r.messages[0].message.find("byte 0 of buffer 0"), std::string::npos) << r.messages[0].message;
  EXPECT_FALSE(r.info.compressed_primitives.at(0).decoded);
}

TEST(Stream, TruncatedStreamInGlbGivesFileOffset) {
  Asset a = MakeAsset(Icosahedron());
  a.gltf["bufferViews"][0]["byteLength"] = a.stream.size() - 3;
  ValidationReport r = ValidateGlb(a);
  ASSERT_EQ(Issues(r), Codes{"EXT_BSPLINE_STREAM_DECODE_FAILED@" + kExt + "/bufferView"});
  const std::string& m = r.messages[0].message;
  EXPECT_TRUE(m.find("TRUNCATED") != std::string::npos || m.find("CORRUPT") != std::string::npos) << m;
  EXPECT_NE(m.find("of the file"), std::string::npos) << m;
}

TEST(Stream, UnsupportedVersion) {
  Asset a = MakeAsset(Tetrahedron());
  a.bin[a.stream_offset + 4] = 9;  // major version
  ValidationReport r = ValidateGltf(a);
  ASSERT_EQ(Issues(r), Codes{"EXT_BSPLINE_STREAM_DECODE_FAILED@" + kExt + "/bufferView"});
  EXPECT_NE(r.messages[0].message.find("UNSUPPORTED_VERSION"), std::string::npos) << r.messages[0].message;
}

TEST(Stream, SharedStreamIsDecodedOnceAndCheckedPerPrimitive) {
  Asset a = MakeAsset(Tetrahedron());
  Json second = Prim(&a);
  second["indices"] = 99;
  a.gltf["meshes"][0]["primitives"].push_back(second);
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"UNRESOLVED_REFERENCE@/meshes/0/primitives/1/indices"});
  EXPECT_EQ(r.info.compressed_primitives.size(), 2u);
  EXPECT_EQ(r.info.primitives_count, 2u);
}

// ----------------------------------------------------------------------------
// Accessors against the decoded stream.

TEST(Accessors, PositionFormat) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["componentType"] = 5123;
  EXPECT_EQ(Issues(ValidateGltf(a)),
            Codes{"EXT_BSPLINE_POSITION_ACCESSOR_INVALID_FORMAT@" + kPrim + "/attributes/POSITION"});
}

TEST(Accessors, PositionMustNotBeNormalized) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["normalized"] = true;
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), Codes{"EXT_BSPLINE_POSITION_ACCESSOR_INVALID_FORMAT@" + kPrim + "/attributes/POSITION"});
  EXPECT_NE(r.messages.at(0).message.find("VEC3/FLOAT normalized"), std::string::npos) << r.messages[0].message;
}

TEST(Accessors, PositionCount) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["count"] = a.decoded.num_vertices() + 1;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_POSITION_COUNT_MISMATCH@" + kPrim + "/attributes/POSITION"});
}

TEST(Accessors, PositionBoundsMissing) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0].erase("min");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_POSITION_BOUNDS_MISSING@/accessors/0"});
  a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["max"] = {1, 2};
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_POSITION_BOUNDS_MISSING@/accessors/0/max"});
}

TEST(Accessors, PositionMinMax) {
  Asset a = MakeAsset(Icosahedron());
  a.gltf["accessors"][0]["min"][1] = a.gltf["accessors"][0]["min"][1].get<double>() - 0.01;
  a.gltf["accessors"][0]["max"][2] = a.gltf["accessors"][0]["max"][2].get<double>() + 0.01;
  EXPECT_EQ(Issues(ValidateGltf(a)), (Codes{"EXT_BSPLINE_POSITION_MIN_MISMATCH@/accessors/0/min/1",
                                            "EXT_BSPLINE_POSITION_MAX_MISMATCH@/accessors/0/max/2"}));
}

TEST(Accessors, PositionBoundsWithinToleranceAreOnlyInexact) {
  Asset a = MakeAsset(Icosahedron());
  // Extent is about 3.2: 1e-6 is inside 1e-6 of it, as a 7-digit writer may
  // round, but no longer the exact binary32 value.
  a.gltf["accessors"][0]["min"][0] = a.gltf["accessors"][0]["min"][0].get<double>() + 1e-6;
  a.gltf["accessors"][0]["max"][0] = a.gltf["accessors"][0]["max"][0].get<double>() - 1e-6;
  ValidationReport r = ValidateGltf(a);
  EXPECT_EQ(Issues(r), (Codes{"EXT_BSPLINE_POSITION_BOUNDS_INEXACT@/accessors/0/min/0",
                              "EXT_BSPLINE_POSITION_BOUNDS_INEXACT@/accessors/0/max/0"}));
  EXPECT_FALSE(HasErrors(r));
  // Digits beyond binary32 precision are fine: the value parses back exactly.
  a = MakeAsset(Icosahedron());
  a.gltf["accessors"][0]["min"][0] = a.gltf["accessors"][0]["min"][0].get<double>() + 1e-12;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
}

TEST(Accessors, IndicesFormat) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][1]["componentType"] = 5126;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INDICES_ACCESSOR_INVALID_FORMAT@" + kPrim + "/indices"});
  a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][1]["type"] = "VEC3";
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INDICES_ACCESSOR_INVALID_FORMAT@" + kPrim + "/indices"});
}

TEST(Accessors, IndicesCount) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][1]["count"] = 3 * a.decoded.num_faces() - 3;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INDICES_COUNT_MISMATCH@" + kPrim + "/indices"});
}

TEST(Accessors, IndicesComponentTypeTooSmall) {
  AssetOptions o;
  o.index_component_type = 5121;
  Asset small = MakeAsset(Grid(14, 15), o);  // 240 vertices fit in UNSIGNED_BYTE
  EXPECT_EQ(Issues(ValidateGltf(small)), Codes{});
  Asset a = MakeAsset(Grid(16, 16), o);  // 289 vertices do not
  ASSERT_GT(a.decoded.num_vertices(), 255u);
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_INDICES_COMPONENT_TYPE_TOO_SMALL@" + kPrim + "/indices"});
}

TEST(Accessors, FallbackMustEqualTheDecodedData) {
  AssetOptions o;
  o.required = false;
  o.fallback = true;
  for (int type : {5121, 5123, 5125}) {
    o.index_component_type = type;
    EXPECT_EQ(Issues(ValidateGltf(MakeAsset(Icosahedron(), o))), Codes{}) << type;
  }
  o.index_component_type = 5123;
  Asset a = MakeAsset(Icosahedron(), o);
  const size_t positions_at = a.gltf["bufferViews"][2]["byteOffset"].get<size_t>();
  a.bin[positions_at + 12 * 3 + 4] ^= 1;  // vertex 3, y: one ulp
  ValidationReport r = ValidateGltf(a);
  ASSERT_EQ(Issues(r), Codes{"EXT_BSPLINE_FALLBACK_MISMATCH@/accessors/0"});
  EXPECT_NE(r.messages[0].message.find("element 3"), std::string::npos) << r.messages[0].message;

  a = MakeAsset(Icosahedron(), o);
  const size_t indices_at = a.gltf["bufferViews"][3]["byteOffset"].get<size_t>();
  std::swap(a.bin[indices_at + 2 * 7], a.bin[indices_at + 2 * 8]);  // indices 7 and 8
  ASSERT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_FALLBACK_MISMATCH@/accessors/1"});

  a = MakeAsset(Icosahedron(), o);
  a.gltf["accessors"][0]["byteOffset"] = 4;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"ACCESSOR_TOO_LONG@/accessors/0"});
}

TEST(Accessors, OtherAttributeCount) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][2]["count"] = 3;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_ATTRIBUTE_COUNT_MISMATCH@" + kPrim + "/attributes/NORMAL"});
}

TEST(Accessors, MorphTargetCount) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"].push_back({{"componentType", 5126}, {"count", a.decoded.num_vertices()}, {"type", "VEC3"}});
  a.gltf["accessors"].push_back({{"componentType", 5126}, {"count", 1}, {"type", "VEC3"}});
  Prim(&a)["targets"] = {{{"POSITION", 3}}, {{"POSITION", 4}}};
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"EXT_BSPLINE_ATTRIBUTE_COUNT_MISMATCH@" + kPrim + "/targets/1/POSITION"});
}

TEST(Accessors, RequiredPropertiesAndTypes) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0].erase("count");
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"UNDEFINED_PROPERTY@/accessors/0"});
  a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][1]["count"] = "12";
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"TYPE_MISMATCH@/accessors/1/count"});
}

// ----------------------------------------------------------------------------
// Buffers and buffer views.

TEST(Buffers, BufferViewTooLong) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["bufferViews"][0]["byteOffset"] = a.bin.size();
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"BUFFER_VIEW_TOO_LONG@/bufferViews/0"});
}

TEST(Buffers, HugeOffsetsDoNotOverflow) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["bufferViews"][0]["byteOffset"] = 18446744073709551615ull;
  a.gltf["bufferViews"][0]["byteLength"] = 2;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"BUFFER_VIEW_TOO_LONG@/bufferViews/0"});
}

TEST(Buffers, DataShorterThanByteLength) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["buffers"][0]["byteLength"] = a.bin.size() + 8;
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"BUFFER_BYTE_LENGTH_MISMATCH@/buffers/0"});
}

TEST(Buffers, InvalidDataUri) {
  for (const char* uri : {"data:application/octet-stream;base64,@@@@", "data:application/octet-stream,abc",
                          "data:application/octet-stream;base64,A"}) {
    Asset a = MakeAsset(Tetrahedron());
    a.gltf["buffers"][0]["uri"] = uri;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"INVALID_URI@/buffers/0/uri"}) << uri;
  }
}

TEST(Buffers, NonRelativeUrisAreNotFollowed) {
  for (const char* uri : {"http://example.com/a.bin", "/etc/hostname", "file:///etc/hostname"}) {
    Asset a = MakeAsset(Tetrahedron());
    a.gltf["buffers"][0]["uri"] = uri;
    EXPECT_EQ(Issues(ValidateGltf(a)), Codes{"IO_ERROR@/buffers/0/uri"}) << uri;
  }
}

TEST(Buffers, MissingGlbData) {
  Asset a = MakeAsset(Tetrahedron());
  const std::string text = a.gltf.dump();  // buffer 0 has no uri, and this is no GLB
  ValidationReport r = ValidateChecked(std::vector<uint8_t>(text.begin(), text.end()), "x.gltf", "", &a.gltf);
  EXPECT_EQ(Issues(r), Codes{"BUFFER_MISSING_GLB_DATA@/buffers/0"});
}

TEST(Buffers, OnlyBuffersTheExtensionNeedsAreLoaded) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["buffers"].push_back({{"byteLength", 4}, {"uri", "does-not-exist.bin"}});
  EXPECT_EQ(Issues(ValidateGltf(a)), Codes{});
}

TEST(Buffers, GlbChunkTooBig) {
  Asset a = MakeAsset(Tetrahedron());
  ValidationReport r = ValidateChecked(ToGlb(a, 8), "x.glb", "", &a.gltf);
  EXPECT_EQ(Issues(r), Codes{"BUFFER_GLB_CHUNK_TOO_BIG@/buffers/0"});
  EXPECT_EQ(r.num_warnings, 1);
}

// ----------------------------------------------------------------------------
// GLB container and JSON syntax.

std::vector<uint8_t> Bytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

TEST(Glb, ShortHeader) {
  EXPECT_EQ(Issues(ValidateChecked({'g', 'l', 'T', 'F', 2, 0, 0, 0}, "x.glb")), Codes{"GLB_UNEXPECTED_END_OF_HEADER@8"});
  EXPECT_EQ(Issues(ValidateChecked({}, "x.glb")), Codes{"GLB_UNEXPECTED_END_OF_HEADER@0"});
}

TEST(Glb, InvalidMagicAndVersion) {
  Asset a = MakeAsset(Tetrahedron());
  std::vector<uint8_t> glb = ToGlb(a);
  glb[0] = 'X';
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb")), Codes{"GLB_INVALID_MAGIC@0"});
  glb = ToGlb(a);
  glb[4] = 1;
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb")), Codes{"GLB_INVALID_VERSION@4"});
}

TEST(Glb, LengthMismatch) {
  Asset a = MakeAsset(Tetrahedron());
  std::vector<uint8_t> glb = AssembleGlb({{kJsonChunk, JsonChunkData(a)}, {kBinChunk, BinChunkData(a)}});
  const size_t size = glb.size();
  glb = AssembleGlb({{kJsonChunk, JsonChunkData(a)}, {kBinChunk, BinChunkData(a)}}, int64_t(size) + 4);
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)), Codes{"GLB_LENGTH_MISMATCH@" + std::to_string(size)});
}

TEST(Glb, ChunkOrderAndTypes) {
  Asset a = MakeAsset(Tetrahedron());
  // BIN first: the first chunk must be JSON.
  std::vector<uint8_t> glb = AssembleGlb({{kBinChunk, BinChunkData(a)}, {kJsonChunk, JsonChunkData(a)}});
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)), Codes{"GLB_UNEXPECTED_FIRST_CHUNK@12"});
  // An unknown chunk between JSON and BIN.
  const std::vector<uint8_t> json = JsonChunkData(a);
  glb = AssembleGlb({{kJsonChunk, json}, {0x12345678, {1, 2, 3, 4}}, {kBinChunk, BinChunkData(a)}});
  const std::string unknown_at = std::to_string(12 + 8 + json.size());
  const std::string bin_at = std::to_string(12 + 8 + json.size() + 12);
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)),
            (Codes{"GLB_UNKNOWN_CHUNK_TYPE@" + unknown_at, "GLB_UNEXPECTED_BIN_CHUNK@" + bin_at}));
  // Two BIN chunks.
  glb = AssembleGlb({{kJsonChunk, json}, {kBinChunk, BinChunkData(a)}, {kBinChunk, {0, 0, 0, 0}}});
  const std::string second_at = std::to_string(12 + 8 + json.size() + 8 + BinChunkData(a).size());
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)), Codes{"GLB_DUPLICATE_CHUNK@" + second_at});
}

TEST(Glb, ChunkLengths) {
  Asset a = MakeAsset(Tetrahedron());
  std::vector<uint8_t> json = Bytes(a.gltf.dump());
  if (json.size() % 4 == 0) json.push_back(' ');
  std::vector<uint8_t> glb = AssembleGlb({{kJsonChunk, json}});
  // No BIN chunk: buffer 0 has no data either.
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)),
            (Codes{"GLB_CHUNK_LENGTH_UNALIGNED@12", "BUFFER_MISSING_GLB_DATA@/buffers/0"}));
  glb = AssembleGlb({{kJsonChunk, {}}});
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb")), (Codes{"GLB_EMPTY_CHUNK@12", "INVALID_JSON@20"}));
  glb = AssembleGlb({});  // a bare header: declared length 12 covers no chunk
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb")),
            (Codes{"GLB_LENGTH_TOO_SMALL@8", "GLB_UNEXPECTED_END_OF_CHUNK_HEADER@12"}));
}

TEST(Glb, EmptyBinChunkIsInformation) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64(a.bin);
  std::vector<uint8_t> json = JsonChunkData(a);
  std::vector<uint8_t> glb = AssembleGlb({{kJsonChunk, json}, {kBinChunk, {}}});
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)),
            Codes{"GLB_EMPTY_BIN_CHUNK@" + std::to_string(12 + 8 + json.size())});
}

TEST(Glb, TruncatedChunks) {
  Asset a = MakeAsset(Tetrahedron());
  std::vector<uint8_t> glb = ToGlb(a);
  const size_t full = glb.size();
  glb.resize(full - 4);  // inside the BIN chunk
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)),
            (Codes{"GLB_UNEXPECTED_END_OF_CHUNK_DATA@" + std::to_string(full - 4), "BUFFER_MISSING_GLB_DATA@/buffers/0"}));
  const size_t bin_header = 12 + 8 + JsonChunkData(a).size();
  glb.resize(bin_header + 3);  // inside the BIN chunk header
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb", "", &a.gltf)),
            (Codes{"GLB_UNEXPECTED_END_OF_CHUNK_HEADER@" + std::to_string(bin_header + 3),
                   "BUFFER_MISSING_GLB_DATA@/buffers/0"}));
}

TEST(Json, InvalidJson) {
  ValidationReport r = ValidateChecked(Bytes("{\"asset\": {\"version\": \"2.0\"} x"), "x.gltf");
  EXPECT_EQ(Issues(r), Codes{"INVALID_JSON@29"});
  EXPECT_FALSE(r.has_info);
  EXPECT_EQ(Issues(ValidateChecked({}, "x.gltf")), Codes{"INVALID_JSON@0"});
  EXPECT_EQ(Issues(ValidateChecked(Bytes("{\"a\": 1e999}"), "x.gltf")).size(), 1u);
}

TEST(Json, InvalidJsonInGlbHasFileOffset) {
  std::vector<uint8_t> glb = AssembleGlb({{kJsonChunk, Bytes("{ x  ")}});
  // Unaligned chunk plus the syntax error at byte 2 of the chunk data (offset 22).
  EXPECT_EQ(Issues(ValidateChecked(glb, "x.glb")), (Codes{"GLB_CHUNK_LENGTH_UNALIGNED@12", "INVALID_JSON@22"}));
}

TEST(Json, StructureTheRulesTouch) {
  EXPECT_EQ(Issues(ValidateChecked(Bytes("[]"), "x.gltf")), Codes{"TYPE_MISMATCH@"});
  EXPECT_EQ(Issues(ValidateChecked(Bytes("{\"meshes\": {}}"), "x.gltf")), Codes{"TYPE_MISMATCH@/meshes"});
  EXPECT_EQ(Issues(ValidateChecked(Bytes("{\"meshes\": [1, {}]}"), "x.gltf")),
            (Codes{"TYPE_MISMATCH@/meshes/0", "UNDEFINED_PROPERTY@/meshes/1"}));
  EXPECT_EQ(Issues(ValidateChecked(Bytes("{\"extensionsUsed\": [1]}"), "x.gltf")),
            Codes{"TYPE_MISMATCH@/extensionsUsed/0"});
  EXPECT_EQ(Issues(ValidateChecked(Bytes("{\"meshes\": [{\"primitives\": [{\"extensions\": 1}]}]}"), "x.gltf")),
            Codes{"TYPE_MISMATCH@/meshes/0/primitives/0/extensions"});
}

// ----------------------------------------------------------------------------
// Report.

TEST(Report, JsonHasTheKhronosShape) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["count"] = 1;
  ValidationReport r = ValidateGltf(a);
  Json j = Json::parse(ReportToJson(r));
  EXPECT_EQ(j["uri"], "test.gltf");
  EXPECT_EQ(j["mimeType"], "model/gltf+json");
  EXPECT_EQ(j["validatorVersion"], kValidatorVersion);
  EXPECT_FALSE(j.contains("validatedAt"));
  EXPECT_EQ(j["issues"]["numErrors"], 1);
  EXPECT_EQ(j["issues"]["numWarnings"], 0);
  EXPECT_EQ(j["issues"]["numInfos"], 0);
  EXPECT_EQ(j["issues"]["numHints"], 0);
  EXPECT_EQ(j["issues"]["truncated"], false);
  ASSERT_EQ(j["issues"]["messages"].size(), 1u);
  const Json& m = j["issues"]["messages"][0];
  EXPECT_EQ(m["code"], "EXT_BSPLINE_POSITION_COUNT_MISMATCH");
  EXPECT_EQ(m["severity"], 0);
  EXPECT_EQ(m["pointer"], kPrim + "/attributes/POSITION");
  EXPECT_FALSE(m.contains("offset"));
  EXPECT_EQ(j["info"]["version"], "2.0");
  EXPECT_EQ(j["info"]["generator"], "splinemesh validator_test");
  EXPECT_EQ(j["info"]["extensionsUsed"], Json({std::string(kExtensionName)}));
  EXPECT_EQ(j["info"]["extensionsRequired"], Json({std::string(kExtensionName)}));
  EXPECT_EQ(j["info"]["primitivesCount"], 1);
  EXPECT_EQ(j["info"]["compressedPrimitivesCount"], 1);
  const Json& p = j["info"]["compressedPrimitives"][0];
  EXPECT_EQ(p["pointer"], kPrim);
  EXPECT_EQ(p["vertices"], 4);
  EXPECT_EQ(p["faces"], 4);
  EXPECT_EQ(p["streamBytes"], a.stream.size());
  EXPECT_TRUE(p["bitsPerVertex"].is_number());
  EXPECT_TRUE(p["sections"].is_object());

  const std::string text = ReportToText(r);
  EXPECT_NE(text.find("Errors: 1, Warnings: 0, Infos: 0, Hints: 0"), std::string::npos) << text;
  EXPECT_NE(text.find("Error: EXT_BSPLINE_POSITION_COUNT_MISMATCH: " + kPrim + "/attributes/POSITION: "),
            std::string::npos)
      << text;
}

TEST(Report, OffsetMessagesAndTimestamp) {
  ValidationReport r = ValidateBytes(nullptr, 0, "x.glb", "", ValidateOptions{});
  Json j = Json::parse(ReportToJson(r));
  EXPECT_EQ(j["issues"]["messages"][0]["offset"], 0);
  EXPECT_FALSE(j.contains("info"));
  const std::string at = j["validatedAt"];
  // 2026-01-31T12:34:56.789Z
  ASSERT_EQ(at.size(), 24u) << at;
  EXPECT_EQ(at[4], '-');
  EXPECT_EQ(at[10], 'T');
  EXPECT_EQ(at.back(), 'Z');
  EXPECT_EQ(ReportToJson(r, -1).find('\n'), std::string::npos);
}

TEST(Report, MaxIssuesTruncatesButKeepsCounts) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["count"] = 1;
  a.gltf["accessors"][1]["count"] = 1;
  a.gltf["accessors"][2]["count"] = 1;
  ValidateOptions o;
  o.max_issues = 1;
  ValidationReport r = ValidateChecked(ToGltf(a), "x.gltf", "", &a.gltf, o);
  EXPECT_EQ(r.messages.size(), 1u);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.num_errors, 3);
  EXPECT_TRUE(HasErrors(r));
  EXPECT_EQ(Json::parse(ReportToJson(r))["issues"]["truncated"], true);
}

TEST(Report, NonUtf8UriIsReplaced) {
  ValidationReport r = ValidateBytes(nullptr, 0, "bad\xff.gltf", "", NoTimestamp());
  EXPECT_TRUE(Json::accept(ReportToJson(r)));
}

}  // namespace
}  // namespace splinemesh::validator::test

// The output formats (spec, "Additions: outputs"): EXR keeps the linear
// floats exactly, unclamped; a 16-bit PNG holds round(clamp(e) * 65535) of
// the encoded value e; the extension picks the format, and a wrong one is
// refused before anything is rendered or written. And read_exr, which
// scenes' EXR images go through.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>
#include <stb_image.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/render.h"
#include "illum/scene_loader.h"
#include "resolve/exr_file.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  fs::path d = test::output_dir() / "image_formats";
  fs::create_directories(d);
  return d;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

WriteOptions bits(int bit_depth) {
  WriteOptions options;
  options.bit_depth = bit_depth;
  return options;
}

test::CommandResult run_cli(const std::string& args) {
  return test::run_command("timeout 30 " + std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

// Every float a renderer may leave before the clamp, and a few it may not.
LinearImage awkward_image() {
  const float values[] = {0.0f,  1.0f,     0.5f,   1.5f, -0.25f,   1e6f,   3.0e-39f /* denormal */,
                          65504, 70000.5f, -1e-7f, 0.1f, 1.0f / 3, 1e-30f, 254.9999f};
  LinearImage image;
  image.width = 7;
  image.height = 5;
  for (int i = 0; i < image.width * image.height; ++i) {
    auto v = [&](int k) { return values[std::size_t(i * 3 + k) % std::size(values)]; };
    image.pixels.push_back({v(0), v(1), v(2)});
  }
  return image;
}

void expect_bitwise_equal(const LinearImage& a, const LinearImage& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(std::bit_cast<uint32_t>(a.pixels[i][c]), std::bit_cast<uint32_t>(b.pixels[i][c]))
          << "pixel " << i << " channel " << c << ": " << a.pixels[i][c] << " vs "
          << b.pixels[i][c];
}

TEST(ImageFormats, ExrKeepsEveryFloatExactlyAboveOneAndBelowZero) {
  LinearImage image = awkward_image();
  fs::path out = dir() / "awkward.exr";
  write_image(out, image, Encoding::srgb);  // the encoding does not touch EXR
  std::string bytes = file_bytes(out);
  ASSERT_GT(bytes.size(), 4u);
  EXPECT_EQ(bytes.substr(0, 4), std::string("\x76\x2f\x31\x01", 4));  // EXR's magic number
  expect_bitwise_equal(read_exr(out), image);
  // The same image, the same bytes.
  std::vector<uint8_t> again = exr_bytes(image);
  EXPECT_EQ(std::string(again.begin(), again.end()), bytes);
  // OpenEXR's own tool reads it: 3 channels of 32-bit floats.
  test::CommandResult header = test::run_command("exrheader " + out.string() + " 2>&1");
  ASSERT_EQ(header.status, 0) << header.out;
  for (const char* channel :
       {"R, 32-bit floating-point", "G, 32-bit floating-point", "B, 32-bit floating-point"})
    EXPECT_NE(header.out.find(channel), std::string::npos) << header.out;
  EXPECT_NE(header.out.find("(0 0) - (6 4)"), std::string::npos) << header.out;
}

// A file written by OpenEXR itself, not by illum: HALF luminance only, its
// data window away from the origin.
TEST(ImageFormats, ReadExrTakesHalfLuminanceAndAnyDataWindow) {
  const int w = 3, h = 2;
  Imath::Box2i window({10, -4}, {10 + w - 1, -4 + h - 1});
  Imf::Header header(Imath::Box2i({0, 0}, {20, 20}), window);
  header.channels().insert("Y", Imf::Channel(Imf::HALF));
  // Each exactly a half.
  const float values[h][w] = {{0.25f, 2.0f, -1.0f}, {0.0f, 1024.0f, 0.5f}};
  Imath::half y[h][w];
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) y[r][c] = Imath::half(values[r][c]);
  fs::path path = dir() / "luminance.exr";
  {
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer frame;
    frame.insert("Y", Imf::Slice::Make(Imf::HALF, &y[0][0], window, sizeof(Imath::half),
                                       sizeof(Imath::half) * w));
    file.setFrameBuffer(frame);
    file.writePixels(h);
  }
  std::uint64_t reserved = 0;
  LinearImage image = read_exr(path, [&](int rw, int rh, std::uint64_t bytes) {
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    reserved = bytes;
  });
  EXPECT_EQ(reserved, std::uint64_t(w * h * 12));
  // A reserve that refuses: the refusal is what the reader throws.
  EXPECT_THROW(read_exr(path, [](int, int, std::uint64_t) { throw InputError("x", "", "no"); }),
               InputError);
  ASSERT_EQ(image.width, w);
  ASSERT_EQ(image.height, h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      Rgb p = image.at(c, r);
      EXPECT_EQ(p.x, values[r][c]);
      EXPECT_EQ(p.y, values[r][c]);
      EXPECT_EQ(p.z, values[r][c]);
    }
}

TEST(ImageFormats, ABadExrIsOneInputErrorNamingTheFile) {
  auto message_of = [](const fs::path& p) -> std::string {
    try {
      read_exr(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  fs::path good = dir() / "to_truncate.exr";
  write_image(good, awkward_image(), Encoding::linear);
  std::string bytes = file_bytes(good);
  fs::path truncated = dir() / "truncated.exr", png = dir() / "not_exr.exr",
           missing = dir() / "missing.exr";
  write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
  write_bytes(png, "\x89PNG\r\n\x1a\nnot an EXR at all");
  fs::remove(missing);
  for (const fs::path& p : {truncated, png, missing}) {
    std::string m = message_of(p);
    EXPECT_EQ(m.rfind(p.string() + ": ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_NE(message_of(missing).find("cannot open"), std::string::npos) << message_of(missing);
  EXPECT_NE(message_of(png).find("cannot read EXR image"), std::string::npos);
  // Every shorter prefix fails cleanly too (no crash, no hang, one error).
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    std::string prefix = bytes.substr(0, n);
    EXPECT_THROW(read_exr_bytes(prefix, "prefix.exr"), InputError) << n;
  }
}

// Decodes a 16-bit PNG to its raw samples (stb keeps them as the file has them).
std::vector<uint16_t> read_png16(const std::string& bytes, int& w, int& h) {
  int channels = 0;
  stbi_us* data = stbi_load_16_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                                           int(bytes.size()), &w, &h, &channels, 3);
  if (!data) return {};
  std::vector<uint16_t> out(data, data + std::size_t(w) * std::size_t(h) * 3);
  stbi_image_free(data);
  return out;
}

// PNG's IHDR: the bit depth is the 25th byte of the file.
int png_bit_depth(const std::string& bytes) {
  return bytes.size() > 24 ? int(uint8_t(bytes[24])) : -1;
}

TEST(ImageFormats, SixteenBitPngHoldsTheRoundedEncodedValues) {
  LinearImage image;
  image.width = 4;
  image.height = 2;
  image.pixels = {
      {0, 0.5f, 1},       {2, -1, 0.001f},      {0.2f, 0.7f, 0.0031308f}, {1e-6f, 0.9999f, 0.25f},
      {0.1f, 0.3f, 0.6f}, {0.8f, 0.05f, 0.95f}, {0.4f, 0.45f, 0.55f},     {3, 0.65f, 0}};
  for (Encoding encoding : {Encoding::srgb, Encoding::linear}) {
    fs::path out = dir() / (encoding == Encoding::srgb ? "srgb16.png" : "linear16.png");
    write_image(out, image, encoding, bits(16));
    std::string bytes = file_bytes(out);
    EXPECT_EQ(png_bit_depth(bytes), 16);
    int w = 0, h = 0;
    std::vector<uint16_t> samples = read_png16(bytes, w, h);
    ASSERT_EQ(w, 4);
    ASSERT_EQ(h, 2);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        // The spec's formulas in double, apart from illum's code.
        double v = std::clamp(double(image.pixels[i][c]), 0.0, 1.0);
        double e = encoding == Encoding::linear ? v
                   : v <= 0.0031308             ? 12.92 * v
                                                : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        double expected = std::round(e * 65535);
        EXPECT_LE(std::abs(double(samples[i * 3 + std::size_t(c)]) - expected), 1.0)
            << i << " " << c;
        // And exactly what quantize16 says of the float encoding.
        float ef =
            encoding == Encoding::srgb ? srgb_from_linear(image.pixels[i][c]) : image.pixels[i][c];
        EXPECT_EQ(samples[i * 3 + std::size_t(c)], quantize16(ef));
      }
  }
  // Hand values: 0.5 linear is 32767.5, rounded up; above 1 is 65535, below 0 is 0.
  EXPECT_EQ(quantize16(0.5f), 32768);
  EXPECT_EQ(quantize16(2.0f), 65535);
  EXPECT_EQ(quantize16(-1.0f), 0);
  EXPECT_EQ(quantize16(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(ImageFormats, BytesGoToEveryFormatAsTheirValues) {
  Image8 grey;
  grey.width = 256;
  grey.height = 1;
  for (int b = 0; b < 256; ++b)
    grey.rgb.insert(grey.rgb.end(), {uint8_t(b), uint8_t(b), uint8_t(255 - b)});
  std::vector<uint8_t> png = image_file_bytes("a.png", grey);
  EXPECT_EQ(png, png_bytes(grey));
  std::vector<uint8_t> png16 = image_file_bytes("a.PNG", grey, bits(16));
  int w = 0, h = 0;
  std::vector<uint16_t> samples = read_png16(std::string(png16.begin(), png16.end()), w, h);
  ASSERT_EQ(samples.size(), grey.rgb.size());
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(samples[i], grey.rgb[i] * 257);
  std::vector<uint8_t> exr = image_file_bytes("a.exr", grey);
  LinearImage back = read_exr_bytes(std::string(exr.begin(), exr.end()), "a.exr");
  for (std::size_t i = 0; i < back.pixels.size(); ++i) {
    EXPECT_EQ(quantize(back.pixels[i].x), grey.rgb[3 * i]);
    EXPECT_EQ(quantize(back.pixels[i].z), grey.rgb[3 * i + 2]);
  }
}

TEST(ImageFormats, WhatCannotBeWrittenIsSaidBeforeAnythingIs) {
  EXPECT_EQ(image_output_problem("out.png"), "");
  EXPECT_EQ(image_output_problem("out.PNG", bits(16)), "");
  EXPECT_EQ(image_output_problem("out.exr"), "");
  EXPECT_EQ(image_output_problem("out.jpeg"), "");
  EXPECT_EQ(image_output_problem("out.tiff"),
            "out.tiff: unknown image format \".tiff\" (.png, .jpg, .jpeg, .exr)");
  EXPECT_EQ(image_output_problem("out"),
            "out: no extension to tell the image format by (.png, .jpg, .jpeg, .exr)");
  EXPECT_EQ(image_output_problem("out.exr", bits(16)),
            "out.exr: a bit depth of 16 is for PNG only (EXR holds 32-bit floats)");
  EXPECT_EQ(image_output_problem("out.jpg", bits(16)),
            "out.jpg: a bit depth of 16 is for PNG only (JPEG has 8 bits)");
  EXPECT_EQ(image_output_problem("out.png", bits(12)), "out.png: a bit depth of 12 (8 or 16)");
  fs::path never = dir() / "never.tiff";
  fs::remove(never);
  EXPECT_THROW(write_image(never, awkward_image(), Encoding::srgb), OutputError);
  EXPECT_FALSE(fs::exists(never));
}

// A lit scene bright enough that some pixels are above 1 before the clamp.
const char* const kBrightScene = R"({"image": {"width": 48, "height": 32},
    "camera": {"position": [0, 2.5, 4], "target": [0, 0.3, 0], "fov_y": 40},
    "lights": [{"type": "directional", "direction": [-1, -1, -1], "intensity": 3,
                "shadow": {"resolution": 64}}],
    "materials": {"shiny": {"ks": [1, 1, 1], "shininess": 20}},
    "objects": [{"primitive": "plane", "size": 4},
                {"primitive": "sphere", "radius": 0.7, "transform": {"translate": [0, 0.7, 0]},
                 "material": "shiny"}]})";

fs::path bright_scene() {
  fs::path p = dir() / "bright.json";
  std::ofstream(p) << kBrightScene;
  return p;
}

// The same lit at a fifth: few pixels saturate.
fs::path dim_scene() {
  std::string text = kBrightScene;
  text.replace(text.find("\"intensity\": 3"), 14, "\"intensity\": 0.6");
  fs::path p = dir() / "dim.json";
  std::ofstream(p) << text;
  return p;
}

TEST(ImageFormats, RenderToExrIsTheLinearImageBeforeTheClamp) {
  fs::path scene = bright_scene(), out = dir() / "bright.exr";
  fs::remove(out);
  test::CommandResult r = run_cli("render " + scene.string() + " --threads 2 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  LinearImage expected = test::render(load_scene_file(scene));
  LinearImage exr = read_exr(out);
  expect_bitwise_equal(exr, expected);
  float brightest = 0;
  for (const Rgb& p : exr.pixels) brightest = std::max({brightest, p.x, p.y, p.z});
  EXPECT_GT(brightest, 1.5f);  // unclamped
  EXPECT_EQ(test::run_command("exrheader " + out.string() + " >/dev/null 2>&1").status, 0);
}

TEST(ImageFormats, RenderWithBitDepth16IsThe8BitImageWithMoreBits) {
  fs::path scene = dim_scene(), png8 = dir() / "dim8.png", png16 = dir() / "dim16.png";
  ASSERT_EQ(run_cli("render " + scene.string() + " -o " + png8.string()).status, 0);
  test::CommandResult r =
      run_cli("render " + scene.string() + " --bit-depth 16 -o " + png16.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::string bytes = file_bytes(png16);
  EXPECT_EQ(png_bit_depth(bytes), 16);
  int w = 0, h = 0;
  std::vector<uint16_t> samples = read_png16(bytes, w, h);
  Image8 eight = read_png(png8);
  ASSERT_EQ(samples.size(), eight.rgb.size());
  // Both round the same encoded value: 16 bits / 257 is within half a step of 8 bits.
  std::size_t finer = 0, between = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_LE(std::abs(double(samples[i]) / 257.0 - eight.rgb[i]), 0.5 + 1e-9) << i;
    between += samples[i] != 0 && samples[i] != 65535;
    finer += samples[i] % 257 != 0;
  }
  // Not 8-bit values widened: most lit values fall between 8-bit steps.
  EXPECT_GT(between, samples.size() / 2);
  EXPECT_GT(finer, between * 9 / 10);
  // `-o -` writes the 16-bit PNG on standard output.
  test::CommandResult piped =
      test::run_command("timeout 30 " + std::string(ILLUM_BINARY) + " render " + scene.string() +
                        " --bit-depth 16 -o - | cmp - " + png16.string());
  EXPECT_EQ(piped.status, 0) << piped.out;
}

TEST(ImageFormats, AWrongFormatOrDepthIsRefusedBeforeRenderingAndWritesNothing) {
  fs::path scene = bright_scene();
  struct Case {
    std::string output, args, message;
  };
  const Case cases[] = {
      {"out.tiff", "", ": unknown image format \".tiff\" (.png, .jpg, .jpeg, .exr)"},
      {"out.jpg", "--bit-depth 16", ": a bit depth of 16 is for PNG only (JPEG has 8 bits)"},
      {"out.exr", "--bit-depth 16",
       ": a bit depth of 16 is for PNG only (EXR holds 32-bit floats)"},
  };
  for (const Case& c : cases) {
    fs::path out = dir() / c.output;
    write_bytes(out, "old");
    // A scene that does not exist: refused before it is read.
    test::CommandResult r =
        run_cli("render /nonexistent.json " + c.args + " --aov shadowmap -o " + out.string());
    EXPECT_EQ(r.status, 2) << c.output;
    EXPECT_EQ(r.out, "illum: " + out.string() + c.message + "\n");
    EXPECT_EQ(file_bytes(out), "old");
  }
  test::CommandResult r = run_cli("render " + scene.string() + " --bit-depth 12 -o x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--bit-depth"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists("x.png"));
}

// --aov's terms beside OUT, named as the spec says; in EXR they add up to
// the image; in PNG the terms are encoded as the image and normals as data.
TEST(ImageFormats, AovTermsAreWrittenBesideTheImageAndAddUpToIt) {
  fs::path scene = dir() / "terms.json";
  write_bytes(scene, R"({"image": {"width": 64, "height": 48},
    "camera": {"position": [0, 2, 4], "target": [0, 0.3, 0]},
    "ambient": [0.2, 0.2, 0.2], "environment": {"color": [0.2, 0.3, 0.4]},
    "lights": [{"type": "spot", "position": [1, 4, 1], "direction": [-1, -4, -1], "cutoff": 50,
                "shadow": {"resolution": 128}},
               {"type": "point", "position": [-2, 2, 2]}],
    "materials": {"m": {"model": "blinn-phong", "kd": [0.6, 0.4, 0.3], "ks": [0.5, 0.5, 0.5],
                        "shininess": 30, "emission": [0.05, 0, 0]}},
    "objects": [{"primitive": "plane", "size": 4},
                {"primitive": "sphere", "radius": 0.6, "material": "m", "transform": {"translate": [0, 0.6, 0]}}]})");
  const std::string terms = "ambient,diffuse,specular,emission,environment";
  const std::vector<std::string> names = {"ambient",      "diffuse",    "specular", "emission",
                                          "environment",  "albedo",     "normal",   "depth",
                                          "visibility.0", "shadowmap.0"};
  for (const std::string& n : names) fs::remove(dir() / ("terms." + n + ".exr"));
  test::CommandResult r =
      run_cli("render " + scene.string() + " -o " + (dir() / "terms.exr").string() + " --aov " +
              terms + ",albedo,normal,depth --aov visibility,shadowmap");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const std::string& n : names) EXPECT_TRUE(fs::exists(dir() / ("terms." + n + ".exr"))) << n;
  EXPECT_FALSE(fs::exists(dir() / "terms.visibility.1.exr"));  // the point light has no shadow map
  const LinearImage image = read_exr(dir() / "terms.exr");
  std::vector<LinearImage> parts;
  for (const char* n : {"ambient", "diffuse", "specular", "emission", "environment"})
    parts.push_back(read_exr(dir() / (std::string("terms.") + n + ".exr")));
  float worst = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    Rgb sum{};
    for (const LinearImage& p : parts) sum += p.pixels[i];
    worst = std::max(worst, length(sum - image.pixels[i]));
  }
  EXPECT_LT(worst, 1e-5f);
  // PNG: the diffuse term sRGB-encoded like the image, the normal (n + 1) / 2.
  fs::path png = dir() / "terms.png";
  ASSERT_EQ(
      run_cli("render " + scene.string() + " -o " + png.string() + " --aov diffuse,normal").status,
      0);
  const Image8 diffuse = read_png(dir() / "terms.diffuse.png");
  const Image8 normal = read_png(dir() / "terms.normal.png");
  const LinearImage diffuse_exr = read_exr(dir() / "terms.diffuse.exr");
  const LinearImage normal_exr = read_exr(dir() / "terms.normal.exr");
  const int x = 32, y = 40;  // on the floor, in front of the ball
  EXPECT_EQ(diffuse.at(x, y)[0], quantize(srgb_from_linear(diffuse_exr.at(x, y).x)));
  EXPECT_EQ(normal.at(x, y)[1], quantize((normal_exr.at(x, y).y + 1) / 2));
  EXPECT_GT(normal.at(x, y)[1], 250);  // the floor's normal is +y
  // `-o -` has nowhere to put them.
  EXPECT_EQ(run_cli("render " + scene.string() + " -o - --aov diffuse").status, 2);
}

// --aov shadowmap takes OUT's format: the normalized depth greys, never
// sRGB-encoded, at full precision in EXR and 16-bit PNG, and the same
// greys as the 8-bit PNG once quantized.
TEST(ImageFormats, ShadowMapsTakeTheOutputsFormatAndPrecision) {
  fs::path scene = bright_scene();
  auto map = [](const std::string& ext) { return dir() / ("sm.shadowmap.0" + ext); };
  for (const char* ext : {".png", ".exr"}) fs::remove(map(ext));
  ASSERT_EQ(
      run_cli("render " + scene.string() + " --aov shadowmap -o " + (dir() / "sm.png").string())
          .status,
      0);
  Image8 eight = read_png(map(".png"));
  ASSERT_EQ(eight.width, 64);
  ASSERT_EQ(
      run_cli("render " + scene.string() + " --aov shadowmap -o " + (dir() / "sm.exr").string())
          .status,
      0);
  LinearImage exr = read_exr(map(".exr"));
  ASSERT_EQ(exr.width, 64);
  std::size_t between = 0;
  for (std::size_t i = 0; i < exr.pixels.size(); ++i) {
    Rgb p = exr.pixels[i];
    EXPECT_TRUE(p.x >= 0 && p.x <= 1 && p.y == p.x && p.z == p.x) << i;
    EXPECT_EQ(quantize(p.x), eight.rgb[3 * i]) << i;
    between += p.x > 0 && p.x < 1;
  }
  EXPECT_GT(between, exr.pixels.size() / 10);  // the casters' depths, not just black and white
  ASSERT_EQ(run_cli("render " + scene.string() + " --aov shadowmap --bit-depth 16 -o " +
                    (dir() / "sm.png").string())
                .status,
            0);
  int w = 0, h = 0;
  std::vector<uint16_t> sixteen = read_png16(file_bytes(map(".png")), w, h);
  ASSERT_EQ(sixteen.size(), exr.pixels.size() * 3);
  for (std::size_t i = 0; i < exr.pixels.size(); ++i)
    EXPECT_EQ(sixteen[3 * i], quantize16(exr.pixels[i].x)) << i;
}

}  // namespace
}  // namespace illum

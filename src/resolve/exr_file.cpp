// OpenEXR through its C++ API, from and to memory: illum's files are always
// written whole into an OutputSet, and read bounded through read_file.h,
// never by OpenEXR opening a path itself.
#include "resolve/exr_file.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cstring>
#include <new>

#include "core/read_file.h"
#include "illum/error.h"

namespace illum {

namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "LinearImage pixels are three packed floats");

// OpenEXR writes through an OStream: this one grows a byte vector, and may
// seek back (the line offset table is written last, at its place).
class ByteVectorStream : public Imf::OStream {
 public:
  ByteVectorStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    std::size_t end = position_ + std::size_t(n);
    if (end > bytes.size()) bytes.resize(end);
    std::memcpy(bytes.data() + position_, c, std::size_t(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = std::size_t(pos); }

  std::vector<uint8_t> bytes;

 private:
  std::size_t position_ = 0;
};

// And reads from an IStream: this one over bytes already in memory, which
// stops at their end instead of reading past it.
class ByteSpanStream : public Imf::IStream {
 public:
  ByteSpanStream(std::string_view bytes, const std::string& name)
      : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || std::size_t(n) > bytes_.size() - position_)
      throw std::runtime_error("unexpected end of file");
    std::memcpy(c, bytes_.data() + position_, std::size_t(n));
    position_ += std::size_t(n);
    return position_ < bytes_.size();
  }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t pos) override {
    position_ = std::size_t(std::min<uint64_t>(pos, bytes_.size()));
  }

 private:
  std::string_view bytes_;
  std::size_t position_ = 0;
};

const char* const kChannels[3] = {"R", "G", "B"};

// OpenEXR decodes on the calling thread only: no pool of its own, so that
// a read or write is as deterministic and confined as the rest of illum.
constexpr int kExrThreads = 0;

LinearImage decode(Imf::InputFile& file, const std::string& name, const ExrReserve& reserve) {
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const int64_t w = int64_t(window.max.x) - window.min.x + 1;
  const int64_t h = int64_t(window.max.y) - window.min.y + 1;
  if (w <= 0 || h <= 0 || w > kMaxExrSide || h > kMaxExrSide)
    throw InputError(name, "",
                     "EXR image of " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels exceeds the limit of " + std::to_string(kMaxExrSide));
  if (reserve) reserve(int(w), int(h), std::uint64_t(w) * std::uint64_t(h) * sizeof(Rgb));
  LinearImage image;
  image.width = int(w);
  image.height = int(h);
  image.pixels.resize(std::size_t(w) * std::size_t(h));
  const Imf::ChannelList& channels = header.channels();
  bool has_rgb = false;
  for (const char* c : kChannels) has_rgb = has_rgb || channels.findChannel(c);
  const bool grey = !has_rgb && channels.findChannel("Y");
  Imf::FrameBuffer frame;
  char* base = reinterpret_cast<char*>(image.pixels.data());
  for (int c = 0; c < (grey ? 1 : 3); ++c)
    frame.insert(grey ? "Y" : kChannels[c],
                 Imf::Slice::Make(Imf::FLOAT, base + sizeof(float) * std::size_t(c), window,
                                  sizeof(Rgb), sizeof(Rgb) * std::size_t(w)));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  if (grey)
    for (Rgb& p : image.pixels) p.y = p.z = p.x;
  return image;
}

}  // namespace

std::vector<uint8_t> exr_bytes(const LinearImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
    throw OutputError("cannot write an empty image as EXR");
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const char* c : kChannels) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::FrameBuffer frame;
  // OpenEXR's slices take a non-const pointer even for writing; it only reads.
  char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()));
  for (int c = 0; c < 3; ++c)
    frame.insert(kChannels[c], Imf::Slice(Imf::FLOAT, base + sizeof(float) * std::size_t(c),
                                          sizeof(Rgb), sizeof(Rgb) * std::size_t(image.width)));
  ByteVectorStream stream;
  {
    Imf::OutputFile file(stream, header, kExrThreads);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  }  // the destructor writes the line offset table
  return std::move(stream.bytes);
}

LinearImage read_exr_bytes(std::string_view bytes, const std::string& name,
                           const ExrReserve& reserve) {
  try {
    ByteSpanStream stream(bytes, name);
    Imf::InputFile file(stream, kExrThreads);
    return decode(file, name, reserve);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // OpenEXR's messages (Iex::BaseExc) often begin with the stream's name
    // already: it is not repeated.
    std::string what = e.what();
    if (what.rfind(name + ": ", 0) == 0) what = what.substr(name.size() + 2);
    throw InputError(name, "", "cannot read EXR image: " + what);
  }
}

LinearImage read_exr(const std::filesystem::path& path, const ExrReserve& reserve) {
  std::string bytes = read_regular_file(path, path.string(), kMaxImageFileBytes);
  return read_exr_bytes(bytes, path.string(), reserve);
}

}  // namespace illum

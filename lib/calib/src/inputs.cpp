// Settings names, boards, image lists and image reading.
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "spinstrike/calib.hpp"

namespace spinstrike::calib {

namespace fs = std::filesystem;

const char* ToString(Detector d) { return d == Detector::kClassic ? "classic" : "sb"; }
const char* ToString(DistortionModel m) { return m == DistortionModel::kFive ? "5" : "rational"; }
const char* ToString(RobustLoss l) {
  switch (l) {
    case RobustLoss::kNone: return "none";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
  }
  return "none";
}
Result<Detector> DetectorFromString(const std::string& s) {
  if (s == "classic") return Detector::kClassic;
  if (s == "sb") return Detector::kSectorBased;
  return Error{"detector: expected classic or sb, got '" + s + "'"};
}
Result<DistortionModel> DistortionModelFromString(const std::string& s) {
  if (s == "5") return DistortionModel::kFive;
  if (s == "rational" || s == "8") return DistortionModel::kRational;
  return Error{"distortion model: expected 5 or rational, got '" + s + "'"};
}
Result<RobustLoss> RobustLossFromString(const std::string& s) {
  if (s == "none") return RobustLoss::kNone;
  if (s == "huber") return RobustLoss::kHuber;
  if (s == "cauchy") return RobustLoss::kCauchy;
  return Error{"robust loss: expected none, huber or cauchy, got '" + s + "'"};
}
int DistortionCount(DistortionModel m) { return m == DistortionModel::kFive ? 5 : 8; }

Violations Board::Validate() const {
  Violations v;
  if (cols < 3 || rows < 3)
    v.push_back("inner corners: expected at least 3x3, got " + std::to_string(cols) + "x" + std::to_string(rows));
  if (!(square_cm > 0.0) || !std::isfinite(square_cm)) v.push_back("square size: expected > 0 cm");
  return v;
}

std::vector<cv::Point3f> Board::ObjectPoints() const {
  std::vector<cv::Point3f> p;
  p.reserve(static_cast<size_t>(cols * rows));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      p.emplace_back(static_cast<float>(c * square_cm), static_cast<float>(r * square_cm), 0.0f);
  return p;
}

namespace {

bool IsImageName(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" ||
         ext == ".pgm" || ext == ".ppm";
}

Result<std::vector<std::string>> Expand(const std::string& pattern) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(pattern, ec)) {
    for (const auto& entry : fs::directory_iterator(pattern, ec))
      if (entry.is_regular_file() && IsImageName(entry.path().string())) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
  } else {
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    if (rc == 0)
      for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
    globfree(&g);
  }
  if (files.empty()) return Error{pattern + ": no image matches this glob or folder"};
  return files;
}

}  // namespace

Result<std::vector<ImagePair>> PairsFromGlobs(const std::string& left_glob, const std::string& right_glob) {
  auto left = Expand(left_glob);
  if (!left) return left.error();
  auto right = Expand(right_glob);
  if (!right) return right.error();
  if (left->size() != right->size())
    return Error{left_glob + " matches " + std::to_string(left->size()) + " images but " + right_glob +
                 " matches " + std::to_string(right->size()) + "; pairs are formed by sorted order"};
  std::vector<ImagePair> pairs;
  for (size_t i = 0; i < left->size(); ++i) pairs.push_back({(*left)[i], (*right)[i]});
  return pairs;
}

Result<std::vector<ImagePair>> PairsFromList(const std::string& list_path) {
  std::error_code ec;
  if (!fs::is_regular_file(list_path, ec)) return Error{list_path + ": image list not found"};
  if (fs::file_size(list_path, ec) == 0) return Error{list_path + ": image list is an empty file"};
  {
    // OpenCV 4.6's XML parser dereferences NULL on a processing instruction ("<?...")
    // after the prolog (found by fuzz_imagelist); image lists never have one.
    std::ifstream in(list_path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // An image list is text: a NUL or other control byte is corrupt data (and OpenCV's
    // parser, which reads up to a NUL, crashes on some).
    for (unsigned char ch : text)
      if (ch < 0x20 && ch != '\t' && ch != '\n' && ch != '\r')
        return Error{list_path + ": cannot parse the image list (XML/YAML): control byte " + std::to_string(ch) +
                     " in the text"};
    // Likewise on a declaration without its closing "?>" ("<?xml version=").
    const size_t first = text.find("<?");
    if (first != std::string::npos && text.find("?>", first + 2) == std::string::npos)
      return Error{list_path + ": cannot parse the image list (XML/YAML): unterminated '<?'"};
    if (first != std::string::npos && text.find("<?", first + 2) != std::string::npos)
      return Error{list_path + ": cannot parse the image list (XML/YAML): '<?' after the XML declaration"};
  }
  cv::FileStorage fs_list;
  try {
    fs_list.open(list_path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    // e.err is OpenCV's reason without its source location; one line.
    std::string why = e.err;
    std::replace(why.begin(), why.end(), '\n', ' ');
    return Error{list_path + ": cannot parse the image list (XML/YAML): " + why};
  } catch (const std::exception& e) {
    return Error{list_path + ": cannot parse the image list (XML/YAML): " + std::string(e.what())};
  }
  if (!fs_list.isOpened()) return Error{list_path + ": cannot open the image list"};
  const cv::FileNode node = fs_list["imagelist"];
  if (node.empty() || !node.isSeq()) return Error{list_path + ": imagelist: expected a sequence of file names"};
  std::vector<std::string> names;
  for (const auto& item : node) {
    if (!item.isString()) return Error{list_path + ": imagelist: expected file names (strings)"};
    names.push_back(static_cast<std::string>(item));
  }
  if (names.empty()) return Error{list_path + ": imagelist: is empty"};
  if (names.size() % 2 != 0)
    return Error{list_path + ": imagelist: expected left/right pairs, got an odd count (" +
                 std::to_string(names.size()) + ")"};
  const fs::path folder = fs::path(list_path).parent_path();
  std::vector<ImagePair> pairs;
  for (size_t i = 0; i < names.size(); i += 2) {
    std::string paths[2];
    for (size_t k = 0; k < 2; ++k) {
      fs::path p(names[i + k]);
      if (p.is_relative()) p = folder / p;
      paths[k] = p.lexically_normal().string();
      if (!fs::is_regular_file(paths[k], ec))
        return Error{list_path + ": imagelist entry " + std::to_string(i + k + 1) + " '" + names[i + k] +
                     "': file not found (" + paths[k] + ")"};
    }
    pairs.push_back({paths[0], paths[1]});
  }
  return pairs;
}

Result<cv::Mat> ReadGrayImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": image not found or unreadable"};
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return Error{path + ": image file is empty"};
  // Decoders hand back partial images for truncated files (libjpeg only warns), so the
  // container's end marker is checked first.
  const bool jpeg = bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8;
  const bool png = bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
  if (jpeg) {
    size_t end = bytes.size();
    while (end > 2 && bytes[end - 1] == 0x00) --end;  // some writers pad with zeros
    if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9)
      return Error{path + ": truncated JPEG (no end-of-image marker)"};
  }
  if (png) {
    static const unsigned char kIend[] = {'I', 'E', 'N', 'D'};
    if (bytes.size() < 20 || !std::equal(kIend, kIend + 4, bytes.end() - 8))
      return Error{path + ": truncated PNG (no IEND chunk)"};
  }
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return Error{path + ": cannot decode image: " + e.msg};
  }
  if (image.empty()) return Error{path + ": cannot decode image (unknown format or corrupt data)"};
  if (image.depth() != CV_8U) image.convertTo(image, CV_8U);
  return image;
}

}  // namespace spinstrike::calib

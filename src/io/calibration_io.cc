#include "vantage/io/calibration_io.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <yaml-cpp/yaml.h>

#include "read_file.h"
#include "vantage/core/error.h"
#include "vantage/core/limits.h"
#include "vantage/core/numbers.h"

namespace vantage {
namespace {

// "<source>:<line>: <field>: <problem>", the format of scenario errors (docs/scenario.md).
[[noreturn]] void Fail(const std::string& source, int line, const std::string& field,
                       const std::string& problem) {
  std::ostringstream message;
  message << source;
  if (line > 0) message << ":" << line;
  message << ": " << field << ": " << problem;
  throw InputError(message.str());
}

// Numbers in messages: as written in the file where that matters (10 significant digits).
std::string Format(double value) { return FormatNumber(value, 10); }

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// Whole-string conversions: "640px" or "" are errors, not 640 or 0.
// Decimal only: strtod also takes hex ("0x267"), which in a calibration is a typing mistake.
bool ToDouble(const std::string& text, double* value) {
  if (!IsDecimalNumber(text)) return false;
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(*value);
}

bool ToInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno != 0 || v < INT32_MIN || v > INT32_MAX) {
    return false;
  }
  *value = static_cast<int>(v);
  return true;
}

// The image size against docs/limits.md, before anything is allocated for it.
void CheckImageSize(const CameraIntrinsics& k, const std::string& source, int line,
                    const std::string& width_field, const std::string& height_field) {
  const std::string limit = ", more than " + std::to_string(kMaxImageSide) + " (docs/limits.md)";
  if (k.width > kMaxImageSide)
    Fail(source, line, width_field, "is " + std::to_string(k.width) + limit);
  if (k.height > kMaxImageSide)
    Fail(source, line, height_field, "is " + std::to_string(k.height) + limit);
  if (static_cast<long>(k.width) * k.height > kMaxImagePixels) {
    Fail(source, line, width_field,
         std::to_string(k.width) + " x " + std::to_string(k.height) + " is more than " +
             std::to_string(kMaxImagePixels) + " pixels (docs/limits.md)");
  }
}

// Checks shared by both file formats, with the file's own field names.
void CheckPinhole(const CameraModel& m, const std::string& source, int line,
                  const std::string& prefix, const char* fx, const char* fy, const char* cx,
                  const char* cy) {
  const CameraIntrinsics& k = m.intrinsics;
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0)) Fail(source, line, prefix + name, "is " + Format(v) + ", not > 0");
  };
  positive(k.fx, fx);
  positive(k.fy, fy);
  if (!(k.cx > -0.5 && k.cx < k.width - 0.5)) {
    Fail(source, line, prefix + cx,
         "is " + Format(k.cx) + " px, outside the image width " + std::to_string(k.width) +
             " (-0.5 < " + cx + " < width - 0.5)");
  }
  if (!(k.cy > -0.5 && k.cy < k.height - 0.5)) {
    Fail(source, line, prefix + cy,
         "is " + Format(k.cy) + " px, outside the image height " + std::to_string(k.height) +
             " (-0.5 < " + cy + " < height - 0.5)");
  }
}

// ---------------------------------------------------------------------------------------------
// ViSP XML, read with libxml2 (DOM, line numbers, no network access, no entity substitution).

struct XmlDocFree {
  void operator()(xmlDoc* doc) const { xmlFreeDoc(doc); }
};
struct XmlParserFree {
  void operator()(xmlParserCtxt* ctxt) const { xmlFreeParserCtxt(ctxt); }
};

std::string Name(const xmlNode* node) { return reinterpret_cast<const char*>(node->name); }

int Line(const xmlNode* node) { return static_cast<int>(xmlGetLineNo(node)); }

std::string Text(const xmlNode* node) {
  xmlChar* content = xmlNodeGetContent(node);
  std::string text = content == nullptr ? "" : reinterpret_cast<const char*>(content);
  xmlFree(content);
  return Trim(text);
}

std::vector<const xmlNode*> ChildElements(const xmlNode* node) {
  std::vector<const xmlNode*> children;
  for (const xmlNode* c = node->children; c != nullptr; c = c->next) {
    if (c->type == XML_ELEMENT_NODE) children.push_back(c);
  }
  return children;
}

// The element children of `parent` by name, for the fields read; each may appear once.
std::map<std::string, const xmlNode*> Fields(const xmlNode* parent, const std::string& path,
                                             const std::vector<std::string>& known, bool strict,
                                             const std::string& source) {
  std::map<std::string, const xmlNode*> fields;
  for (const xmlNode* child : ChildElements(parent)) {
    const std::string name = Name(child);
    bool is_known = false;
    for (const std::string& k : known) is_known = is_known || k == name;
    if (!is_known) {
      if (strict) Fail(source, Line(child), path + "/" + name, "unknown element");
      continue;
    }
    if (fields.count(name) != 0) {
      Fail(source, Line(child), path + "/" + name,
           "appears again (first on line " + std::to_string(Line(fields[name])) + ")");
    }
    fields[name] = child;
  }
  return fields;
}

const xmlNode* Require(const std::map<std::string, const xmlNode*>& fields, const std::string& name,
                       const xmlNode* parent, const std::string& path, const std::string& source) {
  auto it = fields.find(name);
  if (it == fields.end()) Fail(source, Line(parent), path + "/" + name, "missing");
  return it->second;
}

double XmlDouble(const xmlNode* node, const std::string& path, const std::string& source) {
  double value = 0.0;
  const std::string text = Text(node);
  if (!ToDouble(text, &value)) Fail(source, Line(node), path, "\"" + text + "\" is not a number");
  return value;
}

int XmlPositiveInt(const xmlNode* node, const std::string& path, const std::string& source) {
  int value = 0;
  const std::string text = Text(node);
  if (!ToInt(text, &value) || value <= 0) {
    Fail(source, Line(node), path, "\"" + text + "\" is not a positive integer");
  }
  return value;
}

constexpr const char* kWithout = "perspectiveProjWithoutDistortion";
constexpr const char* kWith = "perspectiveProjWithDistortion";
constexpr const char* kKannalaBrandt = "ProjWithKannalaBrandtDistortion";

// A parsed ViSP XML document; `root` is its <root> element. The document is freed before the
// parser context.
struct XmlDocument {
  std::unique_ptr<xmlParserCtxt, XmlParserFree> ctxt;
  std::unique_ptr<xmlDoc, XmlDocFree> doc;
  const xmlNode* root = nullptr;
};

XmlDocument ParseVispXml(const std::string& xml_text, const std::string& source) {
  xmlInitParser();
  XmlDocument xml;
  xml.ctxt.reset(xmlNewParserCtxt());
  VANTAGE_DEMAND(xml.ctxt != nullptr);
  // NONET: never fetch a DTD; NOERROR/NOWARNING: report through the exception, not stderr.
  xml.doc.reset(xmlCtxtReadMemory(xml.ctxt.get(), xml_text.data(),
                                  static_cast<int>(xml_text.size()), source.c_str(), nullptr,
                                  XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
  if (xml.doc == nullptr) {
    const xmlError* error = xmlCtxtGetLastError(xml.ctxt.get());
    std::string what = error != nullptr && error->message != nullptr ? error->message : "";
    Fail(source, error != nullptr ? error->line : 0, "(document)", "malformed XML: " + Trim(what));
  }
  // vpXmlParserCamera writes no DOCTYPE; one here could only declare entities, which text
  // reads would expand (2000 references to a 200 kB entity are 400 MB of text).
  if (xml.doc->intSubset != nullptr) {
    Fail(source, Line(reinterpret_cast<const xmlNode*>(xml.doc->intSubset)), "(document)",
         "a DOCTYPE is not part of a ViSP camera file (entities are not expanded)");
  }
  const xmlNode* root = xmlDocGetRootElement(xml.doc.get());
  if (root == nullptr || Name(root) != "root") {
    Fail(source, root != nullptr ? Line(root) : 0, root != nullptr ? Name(root) : "(document)",
         "the top element must be <root> (vpXmlParserCamera's format)");
  }
  xml.root = root;
  return xml;
}

// The <camera> with the requested name, or the only one (`camera_name` empty).
const xmlNode* FindVispCamera(const xmlNode* root, const std::string& camera_name,
                              const std::string& source) {
  std::vector<const xmlNode*> cameras;
  std::string names;
  for (const xmlNode* child : ChildElements(root)) {
    if (Name(child) != "camera") continue;
    std::string name;
    for (const xmlNode* field : ChildElements(child)) {
      if (Name(field) == "name") name = Text(field);
    }
    names += (names.empty() ? "\"" : ", \"") + name + "\"";
    if (camera_name.empty() || name == camera_name) cameras.push_back(child);
  }
  if (cameras.empty()) {
    Fail(source, Line(root), "root/camera",
         camera_name.empty() ? std::string("no <camera> element")
                             : "no camera named \"" + camera_name + "\" (cameras: " + names + ")");
  }
  if (cameras.size() > 1) {
    Fail(source, Line(cameras[1]), "root/camera",
         std::to_string(cameras.size()) + " cameras" +
             (camera_name.empty() ? std::string(" (") + names + "); name the one to load"
                                  : " named \"" + camera_name + "\""));
  }
  return cameras[0];
}

// The projection models of a <camera>: at most one of each type.
struct VispModels {
  const xmlNode* with = nullptr;            // kWith
  const xmlNode* without = nullptr;         // kWithout
  const xmlNode* kannala_brandt = nullptr;  // kKannalaBrandt
};

VispModels FindVispModels(const xmlNode* camera, const std::string& camera_path,
                          const std::string& source) {
  VispModels models;
  for (const xmlNode* child : ChildElements(camera)) {
    if (Name(child) != "model") continue;
    const std::string path = camera_path + "/model";
    auto model_fields = Fields(child, path, {"type"}, /*strict=*/false, source);
    const std::string type = Text(Require(model_fields, "type", child, path, source));
    const xmlNode** slot = nullptr;
    if (type == kWithout) {
      slot = &models.without;
    } else if (type == kWith) {
      slot = &models.with;
    } else if (type == kKannalaBrandt) {
      slot = &models.kannala_brandt;
    } else {
      Fail(source, Line(model_fields["type"]), path + "/type",
           "\"" + type + "\" is not " + kWithout + ", " + kWith + " or " + kKannalaBrandt);
    }
    if (*slot != nullptr) {
      Fail(source, Line(child), path,
           "a second " + type + " model (first on line " + std::to_string(Line(*slot)) + ")");
    }
    *slot = child;
  }
  return models;
}

// The model `projection` asks for, and its type name.
struct ChosenModel {
  const xmlNode* node = nullptr;
  const char* type = kWithout;
};

ChosenModel ChooseVispModel(const VispModels& models, VispProjection projection,
                            const xmlNode* camera, const std::string& camera_path,
                            const std::string& source) {
  // The acceptable models, most general lens first.
  const ChosenModel kb{models.kannala_brandt, kKannalaBrandt}, with{models.with, kWith},
      without{models.without, kWithout};
  const ChosenModel* order[3] = {&kb, &with, &without};
  std::size_t count = 3;
  if (projection == VispProjection::kWithDistortion) order[0] = &with, count = 1;
  if (projection == VispProjection::kWithoutDistortion) order[0] = &without, count = 1;
  if (projection == VispProjection::kKannalaBrandt) count = 1;
  std::string wanted;
  for (std::size_t i = 0; i < count; ++i) {
    if (order[i]->node != nullptr) return *order[i];
    wanted += (wanted.empty() ? "" : " or ") + std::string(order[i]->type);
  }
  Fail(source, Line(camera), camera_path + "/model", "no " + wanted + " model");
}

// px, py, u0, v0 (and the distortion fields of its type) of the chosen model into `model`.
void ReadVispProjection(const ChosenModel& chosen, const std::string& camera_path,
                        const std::string& source, CameraModel& model) {
  const std::string type = chosen.type;
  const std::string path = camera_path + "/model[" + type + "]";
  std::vector<std::string> names_needed = {"type", "px", "py", "u0", "v0"};
  if (type == kWith) names_needed.insert(names_needed.end(), {"kud", "kdu"});
  if (type == kKannalaBrandt)
    names_needed.insert(names_needed.end(), {"k1", "k2", "k3", "k4", "k5"});
  // Strict like ViSP's read_camera_model: exactly these fields.
  auto values = Fields(chosen.node, path, names_needed, /*strict=*/true, source);
  auto number = [&](const char* name) {
    return XmlDouble(Require(values, name, chosen.node, path, source), path + "/" + name, source);
  };
  model.intrinsics.fx = number("px");
  model.intrinsics.fy = number("py");
  model.intrinsics.cx = number("u0");
  model.intrinsics.cy = number("v0");
  if (type == kWith) {
    // ViSP's forward model u = u0 + px x (1 + kud r^2) is OpenCV's with k1 = kud; kdu (ViSP's
    // fitted inverse) is checked but OpenCV inverts the forward model itself.
    const double kud = number("kud");
    number("kdu");
    model.distortion = {kud, 0.0, 0.0, 0.0};
  }
  if (type == kKannalaBrandt) {
    // ViSP 3.5 projects with r_d = theta + k1 theta^3 + k2 theta^5 + k3 theta^7 + k4 theta^9
    // (vpMeterPixelConversion::convertPointWithKannalaBrandtDistortion), cv::fisheye's model with
    // the same k1..k4; it reads k5 and does not use it, and neither does vantage.
    model.distortion = {number("k1"), number("k2"), number("k3"), number("k4")};
    number("k5");
    model.distortion_model = DistortionModel::kEquidistant;
  }
  CheckPinhole(model, source, Line(chosen.node), path + "/", "px", "py", "u0", "v0");
}

}  // namespace

CameraModel ParseVispCameraXml(const std::string& xml_text, const std::string& source,
                               const std::string& camera_name, VispProjection projection) {
  const XmlDocument xml = ParseVispXml(xml_text, source);
  const xmlNode* camera = FindVispCamera(xml.root, camera_name, source);
  const std::string camera_path = "root/camera";

  // name, sizes and models are read; the subsampling and full sizes are ViSP's record of how the
  // image relates to the sensor, while px..v0 already describe image_width x image_height.
  auto fields =
      Fields(camera, camera_path,
             {"name", "image_width", "image_height", "subsampling_width", "subsampling_height",
              "full_width", "full_height", "additional_information"},
             /*strict=*/false, source);
  CameraModel model;
  model.intrinsics.width =
      XmlPositiveInt(Require(fields, "image_width", camera, camera_path, source),
                     camera_path + "/image_width", source);
  model.intrinsics.height =
      XmlPositiveInt(Require(fields, "image_height", camera, camera_path, source),
                     camera_path + "/image_height", source);
  CheckImageSize(model.intrinsics, source, Line(camera), camera_path + "/image_width",
                 camera_path + "/image_height");

  const VispModels models = FindVispModels(camera, camera_path, source);
  const ChosenModel chosen = ChooseVispModel(models, projection, camera, camera_path, source);
  ReadVispProjection(chosen, camera_path, source, model);
  ValidateCameraModel(model, source);
  return model;
}

CameraModel LoadVispCameraXml(const std::string& path, const std::string& camera_name,
                              VispProjection projection) {
  return ParseVispCameraXml(detail::ReadInputFile(path, "camera"), path, camera_name, projection);
}

// ---------------------------------------------------------------------------------------------
// ROS / OpenCV YAML, read with yaml-cpp.

namespace {

int YamlLine(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// yaml-cpp keeps both entries of a repeated key and lookups see only the first, so a second
// `camera_matrix` would be silently ignored: reject it, at any depth.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& path,
                         const std::string& source) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", source);
    }
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    const std::string where = path.empty() ? key : path + "." + key;
    if (!seen.insert(key).second) Fail(source, YamlLine(entry.first), where, "duplicate key");
    RejectDuplicateKeys(entry.second, where, source);
  }
}

YAML::Node RequireKey(const YAML::Node& map, const std::string& key, const std::string& path,
                      const std::string& source) {
  const YAML::Node node = map[key];
  if (!node.IsDefined() || node.IsNull()) {
    Fail(source, YamlLine(map), path.empty() ? key : path + "." + key, "missing");
  }
  return node;
}

double YamlDouble(const YAML::Node& node, const std::string& path, const std::string& source) {
  double value = 0.0;
  if (!node.IsScalar() || !ToDouble(Trim(node.Scalar()), &value)) {
    Fail(source, YamlLine(node), path, "is not a number");
  }
  return value;
}

int YamlPositiveInt(const YAML::Node& node, const std::string& path, const std::string& source) {
  int value = 0;
  if (!node.IsScalar() || !ToInt(Trim(node.Scalar()), &value) || value <= 0) {
    Fail(source, YamlLine(node), path, "is not a positive integer");
  }
  return value;
}

// {rows, cols, [dt,] data} as both ROS and cv::FileStorage ("!!opencv-matrix") write it.
std::vector<double> YamlMatrix(const YAML::Node& node, const std::string& key,
                               const std::string& source, int* rows, int* cols) {
  if (!node.IsMap()) Fail(source, YamlLine(node), key, "is not a mapping {rows, cols, data}");
  *rows = YamlPositiveInt(RequireKey(node, "rows", key, source), key + ".rows", source);
  *cols = YamlPositiveInt(RequireKey(node, "cols", key, source), key + ".cols", source);
  const YAML::Node dt = node["dt"];
  if (dt.IsDefined() && !(dt.IsScalar() && (dt.Scalar() == "d" || dt.Scalar() == "f"))) {
    Fail(source, YamlLine(dt), key + ".dt", "is not \"d\" or \"f\" (real numbers)");
  }
  const YAML::Node data = RequireKey(node, "data", key, source);
  if (!data.IsSequence()) Fail(source, YamlLine(data), key + ".data", "is not a sequence");
  if (static_cast<long>(data.size()) != static_cast<long>(*rows) * *cols) {
    Fail(source, YamlLine(data), key + ".data",
         "has " + std::to_string(data.size()) + " values for rows " + std::to_string(*rows) +
             " x cols " + std::to_string(*cols));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < data.size(); ++i) {
    values.push_back(YamlDouble(data[i], key + ".data[" + std::to_string(i) + "]", source));
  }
  return values;
}

}  // namespace

namespace {

// The entries of a matrix's data that its shape fixes (its zeros and ones), each checked.
struct FixedEntry {
  int index;
  double value;
};

void CheckFixedEntries(const std::vector<double>& data, std::initializer_list<FixedEntry> fixed,
                       const YAML::Node& node, const std::string& key, const std::string& shape,
                       const std::string& source) {
  for (const FixedEntry& f : fixed) {
    if (data[f.index] != f.value) {
      Fail(source, YamlLine(node["data"]), key + ".data[" + std::to_string(f.index) + "]",
           "is " + Format(data[f.index]) + ", not " + Format(f.value) + " (" + shape + ")");
    }
  }
}

// camera_matrix, checked to be a pinhole without skew, into `k`.
void ReadRosCameraMatrix(const YAML::Node& root, const std::string& source, CameraIntrinsics& k) {
  const YAML::Node matrix_node = RequireKey(root, "camera_matrix", "", source);
  int rows = 0, cols = 0;
  const std::vector<double> K = YamlMatrix(matrix_node, "camera_matrix", source, &rows, &cols);
  if (rows != 3 || cols != 3) {
    Fail(source, YamlLine(matrix_node), "camera_matrix",
         "is " + std::to_string(rows) + "x" + std::to_string(cols) + ", not 3x3");
  }
  // CameraIntrinsics has no skew; a calibration with skew cannot be represented exactly.
  CheckFixedEntries(K, {{1, 0.0}, {3, 0.0}, {6, 0.0}, {7, 0.0}, {8, 1.0}}, matrix_node,
                    "camera_matrix", "a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1] without skew",
                    source);
  k.fx = K[0];
  k.cx = K[2];
  k.fy = K[4];
  k.cy = K[5];
}

// distortion_model and distortion_coefficients into `model`.
void ReadRosDistortion(const YAML::Node& root, const std::string& source, CameraModel& model) {
  std::string distortion_model;
  const YAML::Node model_node = root["distortion_model"];
  if (model_node.IsDefined() && !model_node.IsNull()) {
    distortion_model = model_node.IsScalar() ? model_node.Scalar() : "";
    if (distortion_model != "plumb_bob" && distortion_model != "rational_polynomial" &&
        distortion_model != "equidistant") {
      Fail(source, YamlLine(model_node), "distortion_model",
           "\"" + distortion_model + "\" is not plumb_bob, rational_polynomial or equidistant");
    }
  }
  const bool fisheye = distortion_model == "equidistant";
  if (fisheye) model.distortion_model = DistortionModel::kEquidistant;
  const YAML::Node distortion_node = root["distortion_coefficients"];
  if (!distortion_node.IsDefined() || distortion_node.IsNull()) {
    if (fisheye) {
      Fail(source, YamlLine(model_node), "distortion_coefficients",
           "missing (equidistant needs k1 k2 k3 k4)");
    }
    return;
  }
  int rows = 0, cols = 0;
  model.distortion = YamlMatrix(distortion_node, "distortion_coefficients", source, &rows, &cols);
  if (rows != 1 && cols != 1) {
    Fail(source, YamlLine(distortion_node), "distortion_coefficients",
         "is " + std::to_string(rows) + "x" + std::to_string(cols) + ", not a vector");
  }
  const std::size_t n = model.distortion.size();
  if (fisheye) {
    if (n != 4) {
      Fail(source, YamlLine(distortion_node), "distortion_coefficients",
           "has " + std::to_string(n) + " values for equidistant (k1 k2 k3 k4)");
    }
    return;
  }
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    Fail(source, YamlLine(distortion_node), "distortion_coefficients",
         "has " + std::to_string(n) +
             " values, not 4, 5, 8, 12 or 14 (OpenCV's k1 k2 p1 p2 "
             "[k3 [k4 k5 k6 [s1..s4 [tx ty]]]])");
  }
  if (distortion_model == "plumb_bob" && n > 5) {
    Fail(source, YamlLine(distortion_node), "distortion_coefficients",
         "has " + std::to_string(n) + " values for plumb_bob (k1 k2 p1 p2 k3)");
  }
}

// The rectified camera of projection_matrix P = [fx' 0 cx' Tx; 0 fy' cy' Ty; 0 0 1 0] into `k`
// (Tx, Ty place a stereo pair's second camera in the first one's frame; poses here are in the
// camera's own rectified frame, so they are not used).
void ReadRosProjection(const YAML::Node& root, const std::string& source, CameraIntrinsics& k) {
  const YAML::Node node = root["projection_matrix"];
  if (!node.IsDefined() || node.IsNull()) {
    Fail(source, YamlLine(root), "projection_matrix",
         "missing; rectified images need the projection matrix P");
  }
  int rows = 0, cols = 0;
  const std::vector<double> P = YamlMatrix(node, "projection_matrix", source, &rows, &cols);
  if (rows != 3 || cols != 4) {
    Fail(source, YamlLine(node), "projection_matrix",
         "is " + std::to_string(rows) + "x" + std::to_string(cols) + ", not 3x4");
  }
  CheckFixedEntries(P, {{1, 0.0}, {4, 0.0}, {8, 0.0}, {9, 0.0}, {10, 1.0}, {11, 0.0}}, node,
                    "projection_matrix", "a projection [fx 0 cx Tx; 0 fy cy Ty; 0 0 1 0]", source);
  k.fx = P[0];
  k.cx = P[2];
  k.fy = P[5];
  k.cy = P[6];
}

// A ROS (camera_info_manager) or OpenCV calibration.
CameraModel ParseRosYaml(const YAML::Node& root, const std::string& source,
                         const CalibrationOptions& options) {
  const YAML::Node name_node = root["camera_name"];
  if (!options.camera_name.empty()) {
    const std::string name = name_node.IsScalar() ? name_node.Scalar() : "";
    if (name != options.camera_name) {
      Fail(source, YamlLine(name_node.IsDefined() ? name_node : root), "camera_name",
           name.empty()
               ? "missing; the file names no camera to match \"" + options.camera_name + "\""
               : "is \"" + name + "\", not \"" + options.camera_name + "\"");
    }
  }
  CameraModel model;
  CameraIntrinsics& k = model.intrinsics;
  k.width = YamlPositiveInt(RequireKey(root, "image_width", "", source), "image_width", source);
  k.height = YamlPositiveInt(RequireKey(root, "image_height", "", source), "image_height", source);
  CheckImageSize(k, source, YamlLine(root["image_width"]), "image_width", "image_height");
  ReadRosCameraMatrix(root, source, k);
  ReadRosDistortion(root, source, model);
  CheckPinhole(model, source, YamlLine(root["camera_matrix"]), "camera_matrix.", "fx", "fy", "cx",
               "cy");
  if (options.rectified) {
    ReadRosProjection(root, source, k);
    model.distortion.clear();
    model.distortion_model = DistortionModel::kRadialTangential;
    CheckPinhole(model, source, YamlLine(root["projection_matrix"]), "projection_matrix.", "fx",
                 "fy", "cx", "cy");
  }
  return model;
}

// A Kalibr camchain has one top-level map per camera, cam0, cam1, ..., each with intrinsics.
bool IsKalibrCamchain(const YAML::Node& root) {
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    if (key.rfind("cam", 0) == 0 && key.size() > 3 &&
        key.find_first_not_of("0123456789", 3) == std::string::npos && entry.second.IsMap() &&
        entry.second["intrinsics"].IsDefined()) {
      return true;
    }
  }
  return false;
}

std::vector<double> YamlNumbers(const YAML::Node& node, const std::string& path,
                                const std::string& source, std::size_t count) {
  if (!node.IsSequence() || node.size() != count) {
    Fail(source, YamlLine(node), path, "is not a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) {
    values.push_back(YamlDouble(node[i], path + "[" + std::to_string(i) + "]", source));
  }
  return values;
}

// One camera of a Kalibr camchain (github.com/ethz-asl/kalibr, "Yaml formats"):
//   cam0: {camera_model: pinhole, intrinsics: [fu, fv, pu, pv], resolution: [w, h],
//          distortion_model: radtan | equidistant | none, distortion_coeffs: [...], ...}
CameraModel ParseKalibrCamera(const YAML::Node& root, const std::string& source,
                              const CalibrationOptions& options) {
  std::vector<std::string> names;
  for (const auto& entry : root) names.push_back(entry.first.Scalar());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string name = options.camera_name;
  if (name.empty()) {
    if (names.size() != 1) {
      Fail(source, YamlLine(root), "(document)",
           std::to_string(names.size()) + " cameras (" + list + "); name the one to load");
    }
    name = names[0];
  }
  const YAML::Node cam = root[name];
  if (!cam.IsDefined() || !cam.IsMap()) {
    Fail(source, YamlLine(root), name, "no camera named \"" + name + "\" (cameras: " + list + ")");
  }
  const YAML::Node model_node = RequireKey(cam, "camera_model", name, source);
  if (!(model_node.IsScalar() && model_node.Scalar() == "pinhole")) {
    Fail(source, YamlLine(model_node), name + ".camera_model",
         "\"" + (model_node.IsScalar() ? model_node.Scalar() : std::string()) +
             "\" is not pinhole (the omni, ds and eucm models are not supported)");
  }
  CameraModel model;
  CameraIntrinsics& k = model.intrinsics;
  const YAML::Node resolution = RequireKey(cam, "resolution", name, source);
  if (!resolution.IsSequence() || resolution.size() != 2) {
    Fail(source, YamlLine(resolution), name + ".resolution", "is not a list [width, height]");
  }
  k.width = YamlPositiveInt(resolution[0], name + ".resolution[0]", source);
  k.height = YamlPositiveInt(resolution[1], name + ".resolution[1]", source);
  CheckImageSize(k, source, YamlLine(resolution), name + ".resolution[0]", name + ".resolution[1]");
  const std::vector<double> fc =
      YamlNumbers(RequireKey(cam, "intrinsics", name, source), name + ".intrinsics", source, 4);
  k.fx = fc[0];
  k.fy = fc[1];
  k.cx = fc[2];
  k.cy = fc[3];
  const YAML::Node dm = RequireKey(cam, "distortion_model", name, source);
  const std::string distortion = dm.IsScalar() ? dm.Scalar() : "";
  if (distortion == "radtan" || distortion == "equidistant") {
    // radtan's k1 k2 r1 r2 are OpenCV's k1 k2 p1 p2.
    model.distortion = YamlNumbers(RequireKey(cam, "distortion_coeffs", name, source),
                                   name + ".distortion_coeffs", source, 4);
    if (distortion == "equidistant") model.distortion_model = DistortionModel::kEquidistant;
  } else if (distortion != "none") {
    Fail(source, YamlLine(dm), name + ".distortion_model",
         "\"" + distortion + "\" is not radtan, equidistant or none");
  }
  CheckPinhole(model, source, YamlLine(cam["intrinsics"]), name + ".intrinsics.", "fu", "fv", "pu",
               "pv");
  if (options.rectified) {
    Fail(source, YamlLine(cam), name,
         "a Kalibr camchain holds no rectified projection; rectified images need a ROS "
         "calibration with projection_matrix");
  }
  return model;
}

}  // namespace

CameraModel ParseCameraYaml(const std::string& yaml_text, const std::string& source,
                            const CalibrationOptions& options) {
  // cv::FileStorage starts its files with "%YAML:1.0", which is not a YAML directive; blanking
  // that line (not removing it) keeps yaml-cpp's line numbers right.
  std::string text = yaml_text;
  if (text.rfind("%YAML:", 0) == 0) text.replace(0, text.find('\n'), "#");

  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "(document)", "malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(source, YamlLine(root), "(document)", "is not a mapping");
  RejectDuplicateKeys(root, "", source);
  const CameraModel model = IsKalibrCamchain(root) ? ParseKalibrCamera(root, source, options)
                                                   : ParseRosYaml(root, source, options);
  ValidateCameraModel(model, source);
  return model;
}

CameraModel LoadCameraYaml(const std::string& path, const CalibrationOptions& options) {
  return ParseCameraYaml(detail::ReadInputFile(path, "camera"), path, options);
}

CameraModel LoadCalibration(const std::string& path, const CalibrationOptions& options) {
  if (std::filesystem::path(path).extension() != ".xml") return LoadCameraYaml(path, options);
  VANTAGE_THROW_UNLESS(!options.rectified,
                       path << ": a ViSP camera file holds no rectified projection; rectified "
                               "images need a ROS calibration with projection_matrix");
  return LoadVispCameraXml(path, options.camera_name);
}

}  // namespace vantage

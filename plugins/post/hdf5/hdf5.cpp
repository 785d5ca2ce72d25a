// Post-processor `hdf5`: writes every Array of the result store into <results>/results.h5.
//
// Layout: one dataset per array at the path given by its name ("density/slip" creates group "density"),
// 64-bit IEEE little-endian floats, row-major with the array's shape. String attributes on each dataset:
//   unit             the SI unit ("1" if dimensionless)
//   doc              one-line description
//   dimension_names  1-D array of strings, one per dimension (only when the array names its dimensions)
//   and every extra attribute of the array: a scalar string, except that an attribute K with a companion
//   K_unit (e.g. time = "0.3", time_unit = "s") is a number, a scalar IEEE double, with its unit beside it.
// Dimension scales (HDF5 high-level H5DS): a dimension named d of an array is attached to the 1-D array called
// d in the array's own group or the nearest enclosing one that has it (density/slip's "time" is density/time,
// pi/density/point_03's "x" is pi/x), when that array's length is the dimension's extent; such an array is
// made a dimension scale named d. h5py, xarray (engine h5netcdf) and HDFView then label the axes by themselves.
// An array with an empty shape is written as a 1-D dataset of its data's length. Every Table goes in too, so
// that results.h5 alone holds a run's numbers (a study without arrays, e.g. torque and drag, still gets one):
// group tables/<table name>, one 1-D dataset per column named after it ('/' in a column name becomes '_', a
// repeated name gets _2, _3, ...), with `unit` and `doc` (the table's) attributes and a `column` attribute
// giving the column's position in the CSV. The file is written under a temporary name and renamed into
// place, so results.h5 is either complete or absent.
#include <H5Cpp.h>
#include <hdf5_hl.h>

#include <cerrno>
#include <cstdlib>
#include <drillsim/files.hpp>
#include <drillsim/sdk.hpp>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

/// Silences the HDF5 library's own error printing (failures arrive as exceptions and become a Status)
/// and restores whatever the host had set on exit.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

const H5::StrType& string_type() {
  static const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  return type;
}

void string_attribute(const H5::DataSet& dataset, const std::string& name, const std::string& value) {
  H5::Attribute attribute = dataset.createAttribute(name, string_type(), H5::DataSpace(H5S_SCALAR));
  attribute.write(string_type(), value);
}

void string_list_attribute(const H5::DataSet& dataset, const std::string& name, const std::vector<std::string>& list) {
  const hsize_t count = list.size();
  H5::Attribute attribute = dataset.createAttribute(name, string_type(), H5::DataSpace(1, &count));
  std::vector<const char*> pointers;
  for (const std::string& s : list) pointers.push_back(s.c_str());
  attribute.write(string_type(), pointers.data());
}

/// The number an attribute with a unit holds: the whole text must be one (strtod syntax), nothing else.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE;
}

bool has_attribute(const drillsim::Array& array, const std::string& key) {
  for (const auto& [name, value] : array.attributes)
    if (name == key) return true;
  return false;
}

void number_attribute(const H5::DataSet& dataset, const std::string& name, double value) {
  H5::Attribute attribute = dataset.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_DOUBLE, &value);
}

drillsim::Status check_array(const drillsim::Array& array) {
  DRILLSIM_TRY(drillsim::post::check_relative_name("hdf5", "array", array.name));
  std::size_t elements = 1;
  for (std::size_t extent : array.shape) elements *= extent;
  if (array.shape.empty()) elements = array.data.size();
  if (elements != array.data.size()) {
    std::string shape;
    for (std::size_t extent : array.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(extent);
    return drillsim::Status::invalid("hdf5: array '" + array.name + "' has shape {" + shape + "} (" +
                                     std::to_string(elements) + " values) but holds " +
                                     std::to_string(array.data.size()) + " values");
  }
  const std::size_t rank = array.shape.empty() ? 1 : array.shape.size();
  if (!array.dimension_names.empty() && array.dimension_names.size() != rank) {
    return drillsim::Status::invalid("hdf5: array '" + array.name + "' names " +
                                     std::to_string(array.dimension_names.size()) + " dimensions but has " +
                                     std::to_string(rank));
  }
  std::set<std::string> attributes = {"unit", "doc", "dimension_names"};
  for (const auto& [key, value] : array.attributes) {
    if (!attributes.insert(key).second) {
      return drillsim::Status::invalid("hdf5: array '" + array.name + "' sets attribute '" + key +
                                       "' twice (unit, doc and dimension_names are written by the writer)");
    }
    double number = 0.0;
    if (has_attribute(array, key + "_unit") && !parse_number(value, number))
      return drillsim::Status::invalid("hdf5: array '" + array.name + "' attribute '" + key + "' has a unit ('" + key +
                                       "_unit') but its value '" + value + "' is not a number");
  }
  return drillsim::Status::ok();
}

void write_array(H5::H5File& file, const drillsim::Array& array) {
  std::vector<hsize_t> dims;
  for (std::size_t extent : array.shape) dims.push_back(extent);
  if (dims.empty()) dims.push_back(array.data.size());
  const H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  // HDF5 stamps each object with its creation time unless told not to; without the stamps, the same
  // results give the same file, byte for byte, as every other output does.
  const hid_t untimed_group = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(untimed_group, 0);
  for (std::size_t slash = array.name.find('/'); slash != std::string::npos; slash = array.name.find('/', slash + 1)) {
    const std::string group = array.name.substr(0, slash);
    if (group.empty() || H5Lexists(file.getId(), group.c_str(), H5P_DEFAULT) > 0) continue;
    const hid_t created = H5Gcreate2(file.getId(), group.c_str(), H5P_DEFAULT, untimed_group, H5P_DEFAULT);
    if (created >= 0) H5Gclose(created);
  }
  H5Pclose(untimed_group);
  H5::DSetCreatPropList untimed;
  H5Pset_obj_track_times(untimed.getId(), 0);
  H5::DataSet dataset = file.createDataSet(array.name, H5::PredType::IEEE_F64LE, space, untimed);
  if (!array.data.empty()) dataset.write(array.data.data(), H5::PredType::NATIVE_DOUBLE);
  string_attribute(dataset, "unit", array.unit);
  string_attribute(dataset, "doc", array.doc);
  if (!array.dimension_names.empty()) string_list_attribute(dataset, "dimension_names", array.dimension_names);
  for (const auto& [key, value] : array.attributes) {
    double number = 0.0;
    if (has_attribute(array, key + "_unit") && parse_number(value, number))
      number_attribute(dataset, key, number);
    else
      string_attribute(dataset, key, value);
  }
}

/// For every named dimension, the 1-D array that holds its coordinates: the array called like the dimension in
/// the array's group or the nearest enclosing group, with the dimension's extent. {array, dimension, scale}.
struct ScaleLink {
  std::string array, scale;
  unsigned dimension = 0;
};

std::vector<ScaleLink> scale_links(const std::vector<drillsim::Array>& arrays) {
  std::map<std::string, std::size_t> length;  // 1-D arrays by name
  for (const drillsim::Array& a : arrays)
    if (a.shape.size() <= 1) length[a.name] = a.shape.empty() ? a.data.size() : a.shape.front();
  std::vector<ScaleLink> links;
  for (const drillsim::Array& a : arrays) {
    for (std::size_t d = 0; d < a.dimension_names.size(); ++d) {
      const std::size_t extent = a.shape.empty() ? a.data.size() : a.shape[d];
      std::string group = a.name.substr(0, a.name.rfind('/') == std::string::npos ? 0 : a.name.rfind('/'));
      for (;;) {
        const std::string candidate = (group.empty() ? "" : group + "/") + a.dimension_names[d];
        const auto it = length.find(candidate);
        if (it != length.end() && it->second == extent) {
          if (candidate != a.name) links.push_back({a.name, candidate, static_cast<unsigned>(d)});
          break;
        }
        if (group.empty()) break;
        const std::size_t slash = group.rfind('/');
        group = slash == std::string::npos ? std::string() : group.substr(0, slash);
      }
    }
  }
  // A dimension scale cannot have scales of its own: drop links onto arrays that are themselves scales.
  std::set<std::string> scales;
  for (const ScaleLink& link : links) scales.insert(link.scale);
  std::erase_if(links, [&](const ScaleLink& link) { return scales.count(link.array) > 0; });
  return links;
}

/// Makes each scale array a dimension scale named after its dimension and attaches it (H5DS, high-level API).
void attach_scales(H5::H5File& file, const std::vector<drillsim::Array>& arrays) {
  const std::vector<ScaleLink> links = scale_links(arrays);
  std::set<std::string> made;
  for (const ScaleLink& link : links) {
    const H5::DataSet scale = file.openDataSet(link.scale);
    if (made.insert(link.scale).second) {
      const std::string name = link.scale.substr(link.scale.rfind('/') + 1);
      if (H5DSset_scale(scale.getId(), name.c_str()) < 0)
        throw H5::DataSetIException("H5DSset_scale", "cannot make '" + link.scale + "' a dimension scale");
    }
    const H5::DataSet target = file.openDataSet(link.array);
    if (H5DSattach_scale(target.getId(), scale.getId(), link.dimension) < 0)
      throw H5::DataSetIException("H5DSattach_scale", "cannot attach '" + link.scale + "' to dimension " +
                                                          std::to_string(link.dimension) + " of '" + link.array + "'");
  }
}

/// The tables as 1-D arrays under tables/<name>/<column>.
std::vector<drillsim::Array> table_arrays(const drillsim::ResultStore& store) {
  std::vector<drillsim::Array> out;
  for (const drillsim::Table& table : store.tables) {
    std::set<std::string> seen;
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const drillsim::Column& column = table.columns[c];
      std::string name = column.name.empty() ? "column_" + std::to_string(c) : column.name;
      for (char& ch : name)
        if (ch == '/') ch = '_';
      const std::string base = name;
      for (int k = 2; !seen.insert(name).second; ++k) name = base + "_" + std::to_string(k);
      drillsim::Array a;
      a.name = "tables/" + table.name + "/" + name;
      a.unit = column.unit;
      a.doc = table.doc;
      a.shape = {column.values.size()};
      a.data = column.values;
      a.attributes = {{"column", std::to_string(c)}};
      out.push_back(std::move(a));
    }
  }
  return out;
}

class Hdf5Writer final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() { return {}; }
  explicit Hdf5Writer(const drillsim::ParameterSet&) {}

  drillsim::Status write(const drillsim::ResultStore& store, const std::string& directory,
                         drillsim::WriteReport& report) noexcept override {
    if (store.arrays.empty() && store.tables.empty()) return drillsim::Status::ok();
    const std::string relative = "results.h5";
    const std::filesystem::path target = std::filesystem::path(directory) / relative;
    try {
      drillsim::ResultStore all;
      all.arrays = store.arrays;
      for (drillsim::Array& a : table_arrays(store)) all.arrays.push_back(std::move(a));
      std::set<std::string> names;
      for (const drillsim::Array& array : all.arrays) {
        DRILLSIM_TRY(check_array(array));
        if (!names.insert(array.name).second) {
          return drillsim::Status::invalid("hdf5: two arrays are named '" + array.name + "'");
        }
      }
      DRILLSIM_TRY(drillsim::post::make_parent("hdf5", target));
      const std::filesystem::path temporary = drillsim::post::temporary_sibling(target);
      const drillsim::Status written = write_file(all, temporary, target);
      if (!written) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        return written;
      }
      DRILLSIM_TRY(drillsim::post::commit_file("hdf5", temporary, target));
      report.files.push_back(relative);
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure("hdf5: cannot write '" + target.string() + "': " + error.what());
    }
  }

 private:
  static drillsim::Status write_file(const drillsim::ResultStore& store, const std::filesystem::path& temporary,
                                     const std::filesystem::path& target) {
    QuietHdf5Errors quiet;
    const std::string* current = nullptr;
    try {
      H5::H5File file(temporary.string(), H5F_ACC_TRUNC);
      for (const drillsim::Array& array : store.arrays) {
        current = &array.name;
        write_array(file, array);
      }
      current = nullptr;
      attach_scales(file, store.arrays);
      file.close();
    } catch (const H5::Exception& error) {
      return drillsim::Status::failure("hdf5: cannot write '" + target.string() + "'" +
                                       (current ? " (dataset '" + *current + "')" : std::string()) + ": " +
                                       error.getFuncName() + ": " + error.getDetailMsg());
    }
    return drillsim::Status::ok();
  }
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Hdf5Writer, "hdf5", "1.0.0",
                       "writes every array and table to results.h5 (dataset = array name, tables/<table>/<column>; "
                       "unit, doc, dimension_names attributes)")

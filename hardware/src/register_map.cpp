#include "apscr/hardware/register_map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace apscr::hardware {

using behaviors::ActuatorCommand;
using behaviors::SensorFrame;

std::string_view tableName(Table table) {
  switch (table) {
    case Table::DiscreteInput: return "discrete_input";
    case Table::InputRegister: return "input_register";
    case Table::Coil: return "coil";
    case Table::HoldingRegister: return "holding_register";
  }
  return "?";
}

std::string_view encodingName(Encoding encoding) {
  switch (encoding) {
    case Encoding::Bit: return "bit";
    case Encoding::Int16: return "int16";
    case Encoding::Uint16: return "uint16";
    case Encoding::Int32: return "int32";
  }
  return "?";
}

int encodingWidth(Encoding encoding) { return encoding == Encoding::Int32 ? 2 : 1; }

std::int64_t Channel::rawMin() const {
  switch (encoding) {
    case Encoding::Bit: return 0;
    case Encoding::Int16: return std::numeric_limits<std::int16_t>::min();
    case Encoding::Uint16: return 0;
    case Encoding::Int32: return std::numeric_limits<std::int32_t>::min();
  }
  return 0;
}

std::int64_t Channel::rawMax() const {
  switch (encoding) {
    case Encoding::Bit: return 1;
    case Encoding::Int16: return std::numeric_limits<std::int16_t>::max();
    case Encoding::Uint16: return std::numeric_limits<std::uint16_t>::max();
    case Encoding::Int32: return std::numeric_limits<std::int32_t>::max();
  }
  return 1;
}

std::int64_t Channel::encode(double value) const {
  const double raw = std::round((value - offset) / scale);
  return std::clamp(static_cast<std::int64_t>(std::clamp(raw, -9.0e18, 9.0e18)), rawMin(),
                    rawMax());
}

Block RegisterMap::block(Table table) const {
  int lo = std::numeric_limits<int>::max();
  int hi = -1;
  const auto take = [&](int address, int width) {
    lo = std::min(lo, address);
    hi = std::max(hi, address + width - 1);
  };
  for (const auto* list : {&inputs, &outputs}) {
    for (const Channel& c : *list) {
      if (c.table == table) take(c.address, encodingWidth(c.encoding));
    }
  }
  if (table == Table::HoldingRegister) take(watchdog_register, 1);
  if (hi < 0) return {};
  return {lo, hi - lo + 1};
}

namespace {
const Channel* findIn(const std::vector<Channel>& list, std::string_view field) {
  for (const Channel& c : list) {
    if (c.field == field) return &c;
  }
  return nullptr;
}
}  // namespace

const Channel* RegisterMap::input(std::string_view field) const { return findIn(inputs, field); }
const Channel* RegisterMap::output(std::string_view field) const { return findIn(outputs, field); }

namespace {

class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    std::ostringstream os;
    os << name_;
    if (at.IsDefined() && at.Mark().line >= 0) os << ":" << at.Mark().line + 1;
    os << ": " << what;
    throw RegisterMapError(os.str());
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, "'" + key + "' must be a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, "'" + key + "' must be finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(node, "'" + key + "' must be a number, not '" + node.Scalar() + "'");
    }
  }

  std::int64_t integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v != std::floor(v) || std::abs(v) > 9.0e15) {
      fail(node, "'" + key + "' must be a whole number");
    }
    return static_cast<std::int64_t>(v);
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, "'" + key + "' must be text");
    return node.Scalar();
  }

  void onlyKeys(const YAML::Node& node, const std::set<std::string>& allowed,
                const std::string& where) const {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!allowed.contains(key)) {
        std::string list;
        for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(kv.first, "unknown key '" + key + "' in " + where + " (known: " + list + ")");
      }
    }
  }

 private:
  std::string name_;
};

/// The fields' names of one side, bits or numbers, and each field's place in its table.
struct FieldNames {
  std::set<std::string> bits;
  std::set<std::string> numbers;
  std::map<std::string, std::size_t> index;
};

template <typename Refs>
FieldNames namesOf(const Refs& refs) {
  FieldNames n;
  for (std::size_t k = 0; k < refs.size(); ++k) {
    (refs[k].bit ? n.bits : n.numbers).emplace(refs[k].name);
    n.index.emplace(std::string(refs[k].name), k);
  }
  return n;
}

const FieldNames& fieldNames(bool inputs) {
  static const FieldNames in = namesOf(behaviors::sensorFieldRefs());
  static const FieldNames out = namesOf(behaviors::commandFieldRefs());
  return inputs ? in : out;
}

Channel readChannel(const Reader& r, const std::string& field, const YAML::Node& node, bool input) {
  const bool bit = fieldNames(input).bits.contains(field);
  Channel c;
  c.field = field;
  c.line = node.Mark().line + 1;
  if (!node.IsMap()) r.fail(node, "'" + field + "' must be a mapping");
  const std::string bit_table = input ? "discrete_input" : "coil";
  const std::string word_table = input ? "input_register" : "holding_register";
  const std::string table_key = bit ? bit_table : word_table;
  if (!node[table_key]) {
    const std::string other = bit ? word_table : bit_table;
    if (node[other]) {
      r.fail(node[other], "'" + field + "' is a " + std::string(bit ? "bit" : "number") +
                              " and belongs in a " + table_key + ", not a " + other);
    }
    r.fail(node, "'" + field + "' needs '" + table_key + ": ADDRESS'");
  }
  r.onlyKeys(
      node,
      bit ? std::set<std::string>{bit_table}
          : (input ? std::set<std::string>{word_table, "type", "scale", "offset", "unit", "range",
                                           "fault"}
                   : std::set<std::string>{word_table, "type", "scale", "offset", "unit", "range"}),
      "'" + field + "'");
  const std::int64_t address = r.integer(node[table_key], table_key);
  if (address < 0 || address > 65535) r.fail(node[table_key], "address must be 0 to 65535");
  c.address = static_cast<int>(address);
  if (bit) {
    c.table = input ? Table::DiscreteInput : Table::Coil;
    c.encoding = Encoding::Bit;
    c.min = 0;
    c.max = 1;
    return c;
  }
  c.table = input ? Table::InputRegister : Table::HoldingRegister;
  const std::string type = node["type"] ? r.text(node["type"], "type") : "int16";
  if (type == "int16") {
    c.encoding = Encoding::Int16;
  } else if (type == "uint16") {
    c.encoding = Encoding::Uint16;
  } else if (type == "int32") {
    c.encoding = Encoding::Int32;
  } else {
    r.fail(node["type"], "'" + field + "': type '" + type + "' (int16, uint16 or int32)");
  }
  c.scale = node["scale"] ? r.number(node["scale"], "scale") : 1.0;
  c.offset = node["offset"] ? r.number(node["offset"], "offset") : 0.0;
  if (c.scale == 0.0)
    r.fail(node["scale"], "'" + field + "': a scale of 0 maps every value to one");
  c.unit = node["unit"] ? r.text(node["unit"], "unit") : "";
  const YAML::Node range = node["range"];
  if (!range || !range.IsSequence() || range.size() != 2) {
    r.fail(range ? range : node, "'" + field + "' needs 'range: [MIN, MAX]'");
  }
  c.min = r.number(range[0], "range");
  c.max = r.number(range[1], "range");
  if (!(c.min < c.max)) r.fail(range, "'" + field + "': range minimum must be below its maximum");
  // The range must be representable in the encoding at this scale.
  for (const double v : {c.min, c.max}) {
    const double raw = (v - c.offset) / c.scale;
    if (raw < static_cast<double>(c.rawMin()) - 0.5 ||
        raw > static_cast<double>(c.rawMax()) + 0.5) {
      std::ostringstream os;
      os << "'" << field << "': " << v << " " << c.unit << " is raw " << raw << " at scale "
         << c.scale << ", outside " << type << " (" << c.rawMin() << " to " << c.rawMax()
         << "): an impossible scale";
      r.fail(node["scale"] ? node["scale"] : node, os.str());
    }
  }
  if (input) {
    if (!node["fault"]) {
      r.fail(node, "'" + field + "' needs 'fault: RAW', the value that means a sensor fault");
    }
    const std::int64_t fault = r.integer(node["fault"], "fault");
    if (fault < c.rawMin() || fault > c.rawMax()) {
      r.fail(node["fault"],
             "'" + field + "': fault value " + std::to_string(fault) + " does not fit " + type);
    }
    const double as_value = c.decode(fault);
    if (as_value >= c.min && as_value <= c.max) {
      r.fail(node["fault"], "'" + field + "': fault value " + std::to_string(fault) +
                                " reads as a valid " + std::to_string(as_value) + " " + c.unit);
    }
    c.fault_raw = fault;
  }
  return c;
}

void readChannels(const Reader& r, const YAML::Node& section, const std::string& key, bool input,
                  std::vector<Channel>& out) {
  if (!section || !section.IsMap()) r.fail(section, "'" + key + "' must be a mapping of fields");
  const FieldNames& names = fieldNames(input);
  std::map<std::string, int> seen;
  std::vector<Channel> read;
  for (const auto& kv : section) {
    const std::string field = kv.first.Scalar();
    if (!names.index.contains(field)) {
      r.fail(kv.first, "'" + field + "' is not a field of the robot's " +
                           (input ? "sensors (SensorFrame)" : "commands (ActuatorCommand)"));
    }
    if (const auto it = seen.find(field); it != seen.end()) {
      r.fail(kv.first,
             "'" + field + "' is mapped twice (first at line " + std::to_string(it->second) + ")");
    }
    seen[field] = kv.first.Mark().line + 1;
    read.push_back(readChannel(r, field, kv.second, input));
  }
  for (const auto& [name, k] : names.index) {
    if (!seen.contains(name)) r.fail(section, "'" + key + "' misses '" + name + "'");
  }
  // In the field table's order: a tick finds each field's channel by its place.
  out.assign(read.size(), Channel{});
  for (Channel& c : read) out[names.index.at(c.field)] = std::move(c);
}

}  // namespace

RegisterMap parseRegisterMap(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw RegisterMapError(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Reader r(name);
  if (!root.IsMap()) r.fail(root, "a register map is a mapping");
  r.onlyKeys(root, {"format", "version", "board", "watchdog", "inputs", "outputs"}, "the map");
  if (!root["format"] || r.text(root["format"], "format") != "apscr-register-map") {
    r.fail(root["format"] ? root["format"] : root, "'format: apscr-register-map' is missing");
  }
  RegisterMap map;
  map.source = name;
  if (!root["version"]) r.fail(root, "'version' is missing");
  map.version = static_cast<int>(r.integer(root["version"], "version"));
  if (map.version != 1) {
    r.fail(root["version"], "version " + std::to_string(map.version) + " (this build reads 1)");
  }
  map.board = root["board"] ? r.text(root["board"], "board") : "";
  const YAML::Node wd = root["watchdog"];
  if (!wd || !wd.IsMap())
    r.fail(wd ? wd : root, "'watchdog' (holding_register, timeout_ms) is missing");
  r.onlyKeys(wd, {"holding_register", "timeout_ms"}, "'watchdog'");
  if (!wd["holding_register"] || !wd["timeout_ms"]) {
    r.fail(wd, "'watchdog' needs holding_register and timeout_ms");
  }
  const std::int64_t wd_address = r.integer(wd["holding_register"], "holding_register");
  if (wd_address < 0 || wd_address > 65535)
    r.fail(wd["holding_register"], "address must be 0 to 65535");
  map.watchdog_register = static_cast<int>(wd_address);
  const std::int64_t timeout_ms = r.integer(wd["timeout_ms"], "timeout_ms");
  if (timeout_ms < 10 || timeout_ms > 2000) {
    r.fail(wd["timeout_ms"], "watchdog timeout_ms must be 10 to 2000");
  }
  map.watchdog_timeout = std::chrono::milliseconds(timeout_ms);
  readChannels(r, root["inputs"], "inputs", true, map.inputs);
  readChannels(r, root["outputs"], "outputs", false, map.outputs);

  // The safe state (every output 0 / off) must be writable: it is what goes out on a fault.
  for (const Channel& c : map.outputs) {
    if (c.encoding != Encoding::Bit && !(c.min <= 0.0 && c.max >= 0.0)) {
      throw RegisterMapError(name + ":" + std::to_string(c.line) + ": '" + c.field +
                             "': its range excludes 0, so the safe state could not be written");
    }
  }
  // No two channels on one address of a table (the watchdog counts as a holding register).
  std::map<std::pair<Table, int>, std::string> used;
  const auto claim = [&](Table table, int address, const std::string& who, int line) {
    const auto [it, fresh] = used.emplace(std::make_pair(table, address), who);
    if (!fresh) {
      throw RegisterMapError(name + ":" + std::to_string(line) + ": '" + who + "' and '" +
                             it->second + "' share " + std::string(tableName(table)) + " " +
                             std::to_string(address));
    }
  };
  claim(Table::HoldingRegister, map.watchdog_register, "watchdog", wd.Mark().line + 1);
  for (const auto* list : {&map.inputs, &map.outputs}) {
    for (const Channel& c : *list) {
      for (int k = 0; k < encodingWidth(c.encoding); ++k) {
        if (c.address + k > 65535) {
          throw RegisterMapError(name + ":" + std::to_string(c.line) + ": '" + c.field +
                                 "' runs past address 65535");
        }
        claim(c.table, c.address + k, c.field, c.line);
      }
    }
  }
  // One transaction per table: Modbus caps a read at 2000 bits / 125 registers, a write at
  // 1968 bits / 123 registers.
  const std::pair<Table, int> limits[] = {{Table::DiscreteInput, 2000},
                                          {Table::InputRegister, 125},
                                          {Table::Coil, 1968},
                                          {Table::HoldingRegister, 123}};
  for (const auto& [table, limit] : limits) {
    if (map.block(table).count > limit) {
      throw RegisterMapError(name + ": the " + std::string(tableName(table)) + " channels span " +
                             std::to_string(map.block(table).count) +
                             " addresses, more than one transaction carries (" +
                             std::to_string(limit) + ")");
    }
  }
  return map;
}

RegisterMap readRegisterMap(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RegisterMapError(path.string() + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseRegisterMap(ss.str(), path.string());
}

BusBudget rtuTickBudget(const RegisterMap& map, const SerialLine& line,
                        core::Duration board_turnaround) {
  // Frame sizes of Modbus RTU (address, function, data, CRC-16).
  BusBudget b;
  int frames = 0;
  const auto transaction = [&](int request, int response) {
    ++b.transactions;
    frames += 2;
    b.bytes += request + response;
  };
  if (const Block di = map.block(Table::DiscreteInput); di.count > 0) {
    transaction(8, 5 + (di.count + 7) / 8);  // FC 2
  }
  if (const Block ir = map.block(Table::InputRegister); ir.count > 0) {
    transaction(8, 5 + 2 * ir.count);  // FC 4
  }
  if (const Block co = map.block(Table::Coil); co.count > 0) {
    transaction(9 + (co.count + 7) / 8, 8);  // FC 15
  }
  if (const Block hr = map.block(Table::HoldingRegister); hr.count > 0) {
    transaction(9 + 2 * hr.count, 8);  // FC 16
  }
  const double char_s = static_cast<double>(line.bitsPerCharacter()) / line.baud;
  // 3.5 characters of silence end a frame; a board that keeps the standard's fixed 1.75 ms
  // above 19200 baud says so in the line's min_silence_s.
  const double silence_s = std::max(3.5 * char_s, line.min_silence_s);
  b.bus_s = b.bytes * char_s + frames * silence_s;
  b.total_s = b.bus_s + b.transactions * core::toSeconds(board_turnaround);
  return b;
}

}  // namespace apscr::hardware

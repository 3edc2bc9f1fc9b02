#include "rhp/acquire/hid_descriptor.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace rhp::acquire {

namespace {

// Item types and tags of HID 1.11 §6.2.2.4 .. §6.2.2.8.
enum ItemType : std::uint8_t { kMain = 0, kGlobal = 1, kLocal = 2, kReserved = 3 };
enum MainTag : std::uint8_t {
  kInput = 0x8,
  kOutput = 0x9,
  kCollection = 0xA,
  kFeature = 0xB,
  kEndCollection = 0xC
};
enum GlobalTag : std::uint8_t {
  kUsagePage = 0x0,
  kLogicalMin = 0x1,
  kLogicalMax = 0x2,
  kPhysicalMin = 0x3,
  kPhysicalMax = 0x4,
  kUnitExponent = 0x5,
  kUnit = 0x6,
  kReportSize = 0x7,
  kReportId = 0x8,
  kReportCount = 0x9,
  kPush = 0xA,
  kPop = 0xB,
};
enum LocalTag : std::uint8_t { kUsage = 0x0, kUsageMin = 0x1, kUsageMax = 0x2 };
constexpr std::uint8_t kLongItemPrefix = 0xFE;
constexpr std::uint32_t kApplicationCollection = 0x01;

struct Globals {
  std::uint16_t usage_page = 0;
  std::int64_t logical_min = 0, logical_max = 0;
  std::uint32_t logical_max_raw = 0;  // as unsigned, for the common "min 0, max 0xFF in 1 byte"
  int logical_max_size = 0;
  std::int64_t physical_min = 0, physical_max = 0;
  std::int32_t unit_exponent = 0;
  std::uint32_t unit = 0;
  std::uint32_t report_size = 0;
  std::uint8_t report_id = 0;
  std::uint32_t report_count = 0;
};

// A usage as written: 16-bit ones take the usage page in effect at the Main
// item (HID 1.11 §6.2.2.8), 32-bit ones carry their own page.
struct PendingUsage {
  std::uint32_t value = 0;
  bool extended = false;
};

struct Collection {
  bool application = false;
  std::uint16_t page = 0, usage = 0;
  std::uint8_t index = 0;
};

std::int64_t sign_extend(std::uint32_t v, int bytes) {
  switch (bytes) {
    case 1:
      return static_cast<std::int8_t>(v);
    case 2:
      return static_cast<std::int16_t>(v);
    case 4:
      return static_cast<std::int32_t>(v);
    default:
      return 0;
  }
}

std::int32_t clamp32(std::int64_t v) {
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(v, std::numeric_limits<std::int32_t>::min(),
                                                            std::numeric_limits<std::int32_t>::max()));
}

class Parser {
 public:
  Parser(std::span<const std::uint8_t> d, std::string_view source) : d_(d), source_(source) {}

  Expected<HidReportLayout> run() {
    if (d_.empty()) return fail("the descriptor is empty", 0);
    if (d_.size() > kMaxHidDescriptorBytes) {
      return fail("the descriptor has " + std::to_string(d_.size()) + " bytes; at most " +
                      std::to_string(kMaxHidDescriptorBytes) + " are accepted",
                  0);
    }
    std::size_t at = 0;
    while (at < d_.size()) {
      const std::size_t item = at;
      const std::uint8_t prefix = d_[at];
      if (prefix == kLongItemPrefix) {
        if (at + 3 > d_.size()) return fail("truncated long item", item);
        const std::size_t size = d_[at + 1];
        if (at + 3 + size > d_.size()) return fail("truncated long item", item);
        at += 3 + size;
        continue;
      }
      static constexpr std::array<int, 4> kSizes = {0, 1, 2, 4};
      const int size = kSizes[prefix & 0x3];
      const auto type = static_cast<std::uint8_t>((prefix >> 2) & 0x3);
      const auto tag = static_cast<std::uint8_t>(prefix >> 4);
      if (at + 1 + static_cast<std::size_t>(size) > d_.size()) {
        return fail("truncated item (prefix 0x" + hex(prefix) + " wants " + std::to_string(size) +
                        " data bytes, " + std::to_string(d_.size() - at - 1) + " left)",
                    item);
      }
      std::uint32_t value = 0;
      for (int i = 0; i < size; ++i)
        value |= static_cast<std::uint32_t>(d_[at + 1 + static_cast<std::size_t>(i)]) << (8 * i);
      at += 1 + static_cast<std::size_t>(size);
      Status st;
      switch (type) {
        case kMain:
          st = main_item(tag, value, item);
          break;
        case kGlobal:
          st = global_item(tag, value, size, item);
          break;
        case kLocal:
          st = local_item(tag, value, size, item);
          break;
        default:
          break;  // reserved item type: skipped like an unknown local item
      }
      if (!st) return st.error();
    }
    if (depth_ != 0) {
      return fail(std::to_string(depth_) + " collection(s) still open at the end of the descriptor",
                  d_.size());
    }
    if (fields_ == 0) return fail("the descriptor declares no Input field", d_.size());
    HidReportLayout layout;
    layout.uses_report_ids = uses_ids_;
    for (std::size_t id = 0; id < reports_.size(); ++id) {
      if (!seen_[id]) continue;
      HidReport r = std::move(reports_[id]);
      r.report_id = static_cast<std::uint8_t>(id);
      r.byte_length = static_cast<std::uint32_t>((bits_[id] + 7) / 8);
      layout.reports.push_back(std::move(r));
    }
    return layout;
  }

 private:
  Error fail(const std::string& what, std::size_t offset) const {
    return rhp::fail("hid: " + std::string(source_) + ": report descriptor byte " + std::to_string(offset) +
                     ": " + what);
  }
  static std::string hex(std::uint32_t v) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string s;
    do {
      s.insert(s.begin(), kDigits[v & 0xF]);
      v >>= 4;
    } while (v != 0);
    if (s.size() % 2) s.insert(s.begin(), '0');
    return s;
  }

  Status main_item(std::uint8_t tag, std::uint32_t value, std::size_t item) {
    Status st;
    switch (tag) {
      case kInput:
      case kOutput:
      case kFeature:
        st = data_item(tag, value, item);
        break;
      case kCollection: {
        if (depth_ >= kMaxHidCollectionDepth) {
          return fail("collections nested deeper than " + std::to_string(kMaxHidCollectionDepth), item);
        }
        Collection c;
        c.application = (value & 0xFF) == kApplicationCollection;
        if (!usages_.empty()) {
          const auto [page, usage] = resolve(usages_.front());
          c.page = page;
          c.usage = usage;
        }
        if (c.application) {
          c.index = static_cast<std::uint8_t>(std::min(applications_, 255));
          ++applications_;
        } else if (depth_ > 0) {
          // A physical or logical collection inherits the application it sits in.
          const Collection& outer = stack_[static_cast<std::size_t>(depth_ - 1)];
          c.application = false;
          c.index = outer.index;
        }
        stack_[static_cast<std::size_t>(depth_++)] = c;
        break;
      }
      case kEndCollection:
        if (depth_ == 0) return fail("End Collection without an open collection", item);
        --depth_;
        break;
      default:
        break;  // reserved main tags: nothing to lay out
    }
    clear_locals();
    return st;
  }

  // The innermost Application collection around the current item.
  const Collection* application() const {
    for (int i = depth_ - 1; i >= 0; --i) {
      if (stack_[static_cast<std::size_t>(i)].application) return &stack_[static_cast<std::size_t>(i)];
    }
    return nullptr;
  }

  std::pair<std::uint16_t, std::uint16_t> resolve(const PendingUsage& u) const {
    if (u.extended) return {static_cast<std::uint16_t>(u.value >> 16), static_cast<std::uint16_t>(u.value)};
    return {g_.usage_page, static_cast<std::uint16_t>(u.value)};
  }

  Status data_item(std::uint8_t tag, std::uint32_t flags, std::size_t item) {
    const char* what = tag == kInput ? "Input" : tag == kOutput ? "Output" : "Feature";
    if (g_.report_size == 0) return fail(std::string(what) + " item with Report Size 0", item);
    if (g_.report_id != 0) uses_ids_ = true;
    if (uses_ids_ && g_.report_id == 0) {
      return fail(std::string(what) + " item without a Report ID in a descriptor that uses report ids", item);
    }
    const std::uint64_t bits = std::uint64_t{g_.report_size} * g_.report_count;
    if (tag != kInput) {
      // Output and Feature reports are not read; only check they stay within the cap.
      std::uint64_t& other = (tag == kOutput ? out_bits_ : feature_bits_)[g_.report_id];
      if (other == 0 && g_.report_id != 0) other = 8;
      other += bits;
      if (other > kMaxHidReportBits) {
        return fail(std::string(what) + " report " + std::to_string(g_.report_id) + " grows to " +
                        std::to_string(other) + " bits; at most " + std::to_string(kMaxHidReportBits),
                    item);
      }
      return {};
    }
    const std::size_t id = g_.report_id;
    if (!seen_[id]) {
      seen_[id] = true;
      bits_[id] = id != 0 ? 8 : 0;  // the report id byte comes first
    }
    if (bits_[id] + bits > kMaxHidReportBits) {
      return fail("Input report " + std::to_string(id) + " grows to " + std::to_string(bits_[id] + bits) +
                      " bits; at most " + std::to_string(kMaxHidReportBits),
                  item);
    }
    const bool constant = (flags & 0x1) != 0, variable = (flags & 0x2) != 0, relative = (flags & 0x4) != 0;
    const bool padding = constant && usages_.empty();
    if (!padding) {
      if (fields_ + g_.report_count > kMaxHidFields) {
        return fail("more than " + std::to_string(kMaxHidFields) + " Input fields", item);
      }
      const Collection* app = application();
      std::int64_t lmax = g_.logical_max;
      // Many devices write "Logical Maximum 255" in one byte; with a non-negative
      // minimum the maximum can only have been meant unsigned (Linux reads it so too).
      if (g_.logical_min >= 0 && lmax < g_.logical_min) lmax = g_.logical_max_raw;
      for (std::uint32_t i = 0; i < g_.report_count; ++i) {
        HidField f;
        f.report_id = static_cast<std::uint8_t>(id);
        f.bit_offset = static_cast<std::uint32_t>(bits_[id] + std::uint64_t{i} * g_.report_size);
        f.bit_size = static_cast<std::uint8_t>(g_.report_size);
        if (!usages_.empty()) {
          const std::size_t u = variable ? std::min<std::size_t>(i, usages_.size() - 1) : 0;
          const auto [page, usage] = resolve(usages_[u]);
          f.usage_page = page;
          f.usage = usage;
        } else {
          f.usage_page = g_.usage_page;
        }
        f.logical_min = clamp32(g_.logical_min);
        f.logical_max = clamp32(lmax);
        f.is_variable = variable;
        f.is_relative = relative;
        f.is_constant = constant;
        if (app) {
          f.application_page = app->page;
          f.application_usage = app->usage;
          f.application_index = app->index;
        }
        reports_[id].fields.push_back(f);
      }
      fields_ += g_.report_count;
    }
    bits_[id] += bits;
    return {};
  }

  Status global_item(std::uint8_t tag, std::uint32_t value, int size, std::size_t item) {
    switch (tag) {
      case kUsagePage:
        g_.usage_page = static_cast<std::uint16_t>(value);
        break;
      case kLogicalMin:
        g_.logical_min = sign_extend(value, size);
        break;
      case kLogicalMax:
        g_.logical_max = sign_extend(value, size);
        g_.logical_max_raw = value;
        g_.logical_max_size = size;
        break;
      case kPhysicalMin:
        g_.physical_min = sign_extend(value, size);
        break;
      case kPhysicalMax:
        g_.physical_max = sign_extend(value, size);
        break;
      case kUnitExponent:
        g_.unit_exponent = static_cast<std::int32_t>(sign_extend(value, size));
        break;
      case kUnit:
        g_.unit = value;
        break;
      case kReportSize:
        if (value == 0 || value > 32) {
          return fail("Report Size " + std::to_string(value) + " is outside 1..32", item);
        }
        g_.report_size = value;
        break;
      case kReportId:
        if (value == 0 || value > 255) {
          return fail("Report ID " + std::to_string(value) + " is outside 1..255", item);
        }
        if (!uses_ids_ && any_input_without_id()) {
          return fail("Report ID after Input items that had none", item);
        }
        g_.report_id = static_cast<std::uint8_t>(value);
        uses_ids_ = true;
        break;
      case kReportCount:
        if (value > kMaxHidReportBits) {
          return fail(
              "Report Count " + std::to_string(value) + " is over " + std::to_string(kMaxHidReportBits),
              item);
        }
        g_.report_count = value;
        break;
      case kPush:
        if (pushed_ >= kMaxHidPushDepth)
          return fail("Push deeper than " + std::to_string(kMaxHidPushDepth), item);
        push_[static_cast<std::size_t>(pushed_++)] = g_;
        break;
      case kPop:
        if (pushed_ == 0) return fail("Pop without Push", item);
        g_ = push_[static_cast<std::size_t>(--pushed_)];
        break;
      default:
        break;  // reserved global tags are skipped
    }
    return {};
  }

  bool any_input_without_id() const { return seen_[0]; }

  Status local_item(std::uint8_t tag, std::uint32_t value, int size, std::size_t item) {
    switch (tag) {
      case kUsage:
        return add_usage(PendingUsage{value, size == 4}, item);
      case kUsageMin:
        usage_min_ = PendingUsage{value, size == 4};
        break;
      case kUsageMax:
        usage_max_ = PendingUsage{value, size == 4};
        break;
      default:
        return {};  // designators, strings, delimiters: not needed to lay out reports
    }
    if (usage_min_ && usage_max_) {
      const PendingUsage lo = *usage_min_, hi = *usage_max_;
      usage_min_.reset();
      usage_max_.reset();
      // An extended minimum carries the page; a 16-bit maximum then means the same page.
      const bool extended = lo.extended || hi.extended;
      std::uint32_t lo_v = lo.value, hi_v = hi.value;
      if (extended && !hi.extended) hi_v = (lo.value & 0xFFFF0000u) | (hi_v & 0xFFFF);
      if (extended && !lo.extended) lo_v = (hi.value & 0xFFFF0000u) | (lo_v & 0xFFFF);
      if (hi_v < lo_v) {
        return fail("Usage Minimum 0x" + hex(lo_v) + " is above Usage Maximum 0x" + hex(hi_v), item);
      }
      if (hi_v - lo_v >= kMaxHidUsageRange || (lo_v >> 16) != (hi_v >> 16)) {
        return fail("usage range 0x" + hex(lo_v) + "..0x" + hex(hi_v) + " is larger than " +
                        std::to_string(kMaxHidUsageRange) + " usages",
                    item);
      }
      for (std::uint32_t u = lo_v;; ++u) {
        Status st = add_usage(PendingUsage{u, extended}, item);
        if (!st) return st;
        if (u == hi_v) break;
      }
    }
    return {};
  }

  Status add_usage(PendingUsage u, std::size_t item) {
    if (usages_.size() >= kMaxHidUsages) {
      return fail("more than " + std::to_string(kMaxHidUsages) + " usages for one item", item);
    }
    usages_.push_back(u);
    return {};
  }

  void clear_locals() {
    usages_.clear();
    usage_min_.reset();
    usage_max_.reset();
  }

  std::span<const std::uint8_t> d_;
  std::string_view source_;
  Globals g_;
  std::array<Globals, kMaxHidPushDepth> push_{};
  int pushed_ = 0;
  std::array<Collection, kMaxHidCollectionDepth> stack_{};
  int depth_ = 0;
  int applications_ = 0;
  std::vector<PendingUsage> usages_;
  std::optional<PendingUsage> usage_min_, usage_max_;
  bool uses_ids_ = false;
  std::size_t fields_ = 0;
  std::array<HidReport, 256> reports_{};
  std::array<bool, 256> seen_{};
  std::array<std::uint64_t, 256> bits_{};
  std::array<std::uint64_t, 256> out_bits_{}, feature_bits_{};
};

}  // namespace

const HidReport* HidReportLayout::find(std::uint8_t report_id) const {
  for (const HidReport& r : reports) {
    if (r.report_id == report_id) return &r;
  }
  return nullptr;
}

std::size_t HidReportLayout::field_count() const {
  std::size_t n = 0;
  for (const HidReport& r : reports) n += r.fields.size();
  return n;
}

std::uint32_t HidReportLayout::max_report_bytes() const {
  std::uint32_t n = 0;
  for (const HidReport& r : reports) n = std::max(n, r.byte_length);
  return n;
}

Expected<HidReportLayout> parse_hid_descriptor(std::span<const std::uint8_t> descriptor,
                                               std::string_view source) {
  return Parser(descriptor, source).run();
}

std::optional<std::int32_t> extract(const HidField& field, std::span<const std::uint8_t> report) {
  if (field.bit_size == 0 || field.bit_size > 32) return std::nullopt;
  if (field.report_id != 0 && (report.empty() || report[0] != field.report_id)) return std::nullopt;
  const std::uint64_t end_bit = std::uint64_t{field.bit_offset} + field.bit_size;
  if ((end_bit + 7) / 8 > report.size()) return std::nullopt;
  std::uint64_t v = 0;
  const std::size_t first = field.bit_offset / 8, last = static_cast<std::size_t>((end_bit - 1) / 8);
  for (std::size_t b = last + 1; b-- > first;) v = (v << 8) | report[b];
  v >>= field.bit_offset % 8;
  const std::uint64_t mask = field.bit_size == 32 ? 0xFFFFFFFFull : ((1ull << field.bit_size) - 1);
  v &= mask;
  if (field.logical_min < 0 && field.bit_size < 32 && (v >> (field.bit_size - 1)) != 0) v |= ~mask;
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
}

}  // namespace rhp::acquire

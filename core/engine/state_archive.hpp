// Binary archives of a simulation's state in memory, for checkpoints: one `serialize(archive)`
// member per class walks its state, and the same walk writes (StateWriter) or reads
// (StateReader), so saving and restoring cannot drift apart. Bytes are native (a checkpoint
// resumes on the machine kind that wrote it); files are core/io's business.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace interphase {

/// A checkpoint that cannot be read: truncated, corrupt, or written by another build or scene.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <class T>
concept Sequence = requires(T c, std::size_t n) {
  c.size();
  c.data();
  c.resize(n);
  typename T::value_type;
};
}  // namespace detail

class StateWriter {
 public:
  static constexpr bool reading = false;

  template <class T>
  requires std::is_trivially_copyable_v<T>
  void operator()(const T& v) { raw(&v, sizeof v); }
  void operator()(const std::string& s) {
    operator()(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  template <detail::Sequence C>
  requires std::is_trivially_copyable_v<typename C::value_type>
  void operator()(const C& c) {
    operator()(static_cast<std::uint64_t>(c.size()));
    raw(c.data(), c.size() * sizeof(typename C::value_type));
  }
  /// Writes a label the reader must find unchanged (a section name, a model's description).
  void expect(std::string_view what, const std::string& value) {
    operator()(std::string(what));
    operator()(value);
  }

  [[nodiscard]] const std::string& bytes() const noexcept { return bytes_; }

 private:
  void raw(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class StateReader {
 public:
  static constexpr bool reading = true;

  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  template <class T>
  requires std::is_trivially_copyable_v<T>
  void operator()(T& v) { raw(&v, sizeof v); }
  void operator()(std::string& s) {
    s.resize(length(1));
    raw(s.data(), s.size());
  }
  template <detail::Sequence C>
  requires std::is_trivially_copyable_v<typename C::value_type>
  void operator()(C& c) {
    c.resize(length(sizeof(typename C::value_type)));
    raw(c.data(), c.size() * sizeof(typename C::value_type));
  }
  void expect(std::string_view what, const std::string& value) {
    std::string label, found;
    operator()(label);
    operator()(found);
    if (label != what)
      throw StateError("checkpoint: expected section '" + std::string(what) + "', found '" + label + "'");
    if (found != value)
      throw StateError("checkpoint: " + std::string(what) + " is '" + found + "' in the checkpoint but '" + value +
                       "' here");
  }

  [[nodiscard]] bool done() const noexcept { return at_ == bytes_.size(); }

 private:
  /// A stored element count, checked against what is left so corrupt data cannot ask for more.
  std::size_t length(std::size_t element_size) {
    std::uint64_t n = 0;
    operator()(n);
    if (element_size > 0 && n > (bytes_.size() - at_) / element_size)
      throw StateError("checkpoint: truncated or corrupt");
    return static_cast<std::size_t>(n);
  }
  void raw(void* p, std::size_t n) {
    if (n > bytes_.size() - at_) throw StateError("checkpoint: truncated or corrupt");
    if (n > 0) std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

/// The state of anything with a `serialize(archive)` member, as bytes.
template <class T>
[[nodiscard]] std::string save_state_of(const T& object) {
  StateWriter w;
  const_cast<T&>(object).serialize(w);  // the writer only reads
  return w.bytes();
}

/// Restores what save_state_of wrote; throws StateError if the bytes do not fit exactly.
template <class T>
void restore_state_of(T& object, std::string_view bytes) {
  StateReader r(bytes);
  object.serialize(r);
  if (!r.done()) throw StateError("checkpoint: trailing bytes after the saved state");
}

}  // namespace interphase

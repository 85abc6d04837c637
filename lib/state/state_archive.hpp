#pragma once
// A run's state as plain named arrays (DESIGN.md §9): what the next step reads, exported by the
// Simulation and its terms and imported into a freshly built one. The engine knows no files:
// app/checkpoint writes an archive to disk and reads it back. Values are raw bytes of this
// machine (a checkpoint is for resuming on the same kind of machine).

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "lib/math.hpp"

namespace fiberdem {

/// An archive entry that is missing or has the wrong size or element type.
class StateError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Eigen's fixed-size vectors and matrices, stored as their coefficients.
template <class T>
struct IsEigenMatrix : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct IsEigenMatrix<Eigen::Matrix<S, R, C, O, MR, MC>> : std::true_type {};

class StateArchive {
  public:
    /// One named array: the size of one element [bytes] and the elements' bytes, held (bytes)
    /// or, for put_view, seen in the array they belong to (view).
    struct Entry {
        std::uint32_t element_size = 0;
        std::vector<unsigned char> bytes;
        const unsigned char* view = nullptr;
        std::size_t view_size = 0;
        const unsigned char* data() const { return view != nullptr ? view : bytes.data(); }
        std::size_t size() const { return view != nullptr ? view_size : bytes.size(); }
    };

    /// Stores an array of plain values (or of Vec3, Quat, Eigen::Vector3f, as their
    /// coefficients) under `name`, replacing an entry of that name.
    template <class T>
    void put(const std::string& name, const std::vector<T>& values) {
        Entry& e = entries_[name];
        e.element_size = sizeof(T);
        e.bytes.resize(values.size() * sizeof(T));
        for (std::size_t k = 0; k < values.size(); ++k) store(values[k], &e.bytes[k * sizeof(T)]);
    }
    /// As put, without a copy: the entry sees the array's own bytes, which must neither change
    /// nor move while the archive is in use (a checkpoint written at once: no step between).
    /// Their layout is the one put stores (Eigen's coefficients in order, plain values as they
    /// are).
    template <class T>
    void put_view(const std::string& name, const std::vector<T>& values) {
        if constexpr (std::is_same_v<T, Quat>) {
            static_assert(sizeof(Quat) == 4 * sizeof(double));
        } else if constexpr (IsEigenMatrix<T>::value) {
            static_assert(sizeof(T) == sizeof(typename T::Scalar) * T::SizeAtCompileTime);
        } else {
            static_assert(std::is_trivially_copyable_v<T>);
        }
        Entry& e = entries_[name];
        e.element_size = sizeof(T);
        e.bytes.clear();
        e.view = values.empty() ? empty_ : reinterpret_cast<const unsigned char*>(values.data());
        e.view_size = values.size() * sizeof(T);
    }
    template <class T>
    void put_value(const std::string& name, const T& value) {
        put(name, std::vector<T>{value});
    }

    /// The array stored under `name`. Throws StateError naming it when it is missing or its
    /// element size is not sizeof(T).
    template <class T>
    std::vector<T> get(const std::string& name) const {
        const Entry& e = entry(name, sizeof(T));
        std::vector<T> values(e.size() / sizeof(T));
        for (std::size_t k = 0; k < values.size(); ++k) load(e.data() + k * sizeof(T), values[k]);
        return values;
    }
    /// As get, and the array must have `count` elements (StateError otherwise).
    template <class T>
    std::vector<T> get(const std::string& name, std::size_t count) const {
        std::vector<T> values = get<T>(name);
        if (values.size() != count)
            throw StateError("state array \"" + name + "\" has " + std::to_string(values.size()) +
                             " elements, expected " + std::to_string(count));
        return values;
    }
    template <class T>
    T get_value(const std::string& name) const {
        return get<T>(name, 1)[0];
    }

    bool contains(const std::string& name) const { return entries_.count(name) > 0; }
    /// Every entry, ordered by name (the order a file lists them in).
    const std::map<std::string, Entry>& entries() const { return entries_; }
    /// Adds an entry as read from a file.
    void insert(const std::string& name, Entry e) { entries_[name] = std::move(e); }

  private:
    const Entry& entry(const std::string& name, std::size_t element_size) const {
        const auto it = entries_.find(name);
        if (it == entries_.end()) throw StateError("state array \"" + name + "\" is missing");
        if (it->second.element_size != element_size)
            throw StateError("state array \"" + name + "\" has elements of " +
                             std::to_string(it->second.element_size) + " bytes, expected " +
                             std::to_string(element_size));
        return it->second;
    }

    // Eigen's fixed-size types are not formally trivially copyable: their coefficients are.
    template <class T>
    static void store(const T& value, unsigned char* out) {
        if constexpr (std::is_same_v<T, Quat>) {
            std::memcpy(out, value.coeffs().data(), sizeof(T));
        } else if constexpr (IsEigenMatrix<T>::value) {
            static_assert(sizeof(T) == sizeof(typename T::Scalar) * T::SizeAtCompileTime);
            std::memcpy(out, value.data(), sizeof(T));
        } else {
            static_assert(std::is_trivially_copyable_v<T>);
            std::memcpy(out, &value, sizeof(T));
        }
    }
    template <class T>
    static void load(const unsigned char* in, T& value) {
        if constexpr (std::is_same_v<T, Quat>) {
            std::memcpy(value.coeffs().data(), in, sizeof(T));
        } else if constexpr (IsEigenMatrix<T>::value) {
            std::memcpy(value.data(), in, sizeof(T));
        } else {
            std::memcpy(&value, in, sizeof(T));
        }
    }

    std::map<std::string, Entry> entries_;
    /// What an empty array's view points to (a view is never null).
    static inline const unsigned char empty_[1] = {0};
};

}  // namespace fiberdem

// A zero-initialised array of trivially copyable T on transparent huge pages where the kernel
// offers them (Linux, THP "madvise" or "always"), else on ordinary pages. For large buffers that
// are walked with big strides, such as the bloom FFT's column-major spectrum (72 MiB at 4K):
// with 4 KiB pages each column step is a TLB miss, with 2 MiB pages almost none are.
#pragma once

#include "core/image.h"  // advise_huge_pages

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace otm {

template <class T>
class HugeArray {
    static_assert(std::is_trivially_copyable_v<T>, "HugeArray zero-fills its storage");

public:
    HugeArray() = default;
    explicit HugeArray(size_t n) : n_(n)
    {
        constexpr size_t kHuge = size_t(2) << 20;  // 2 MiB, the x86-64 huge page
        const size_t bytes = std::max<size_t>(n * sizeof(T), 1);
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p)
            throw std::bad_alloc();
        advise_huge_pages(p, rounded);
        std::memset(p, 0, bytes);
        p_.reset(static_cast<T*>(p));
    }
    T* data() { return p_.get(); }
    const T* data() const { return p_.get(); }
    size_t size() const { return n_; }
    T& operator[](size_t i) { return p_.get()[i]; }
    const T& operator[](size_t i) const { return p_.get()[i]; }
    T* begin() { return data(); }
    T* end() { return data() + n_; }
    const T* begin() const { return data(); }
    const T* end() const { return data() + n_; }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> p_;
    size_t n_ = 0;
};

}  // namespace otm

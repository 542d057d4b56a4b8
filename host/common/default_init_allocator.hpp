// An allocator for large arrays that are written in full after they are sized.
#pragma once

#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace clshade {

// An allocator whose value-initialisation leaves a trivially constructible element unwritten, so
// that a vector's size can be set without writing it; every other use is std::allocator's.
// Why: sizing a std::vector of tens of megabytes zero-fills it on one thread, faulting in every
// fresh page there, only for the real values to be written over it. With this allocator the
// threads that write the values touch the pages first, in parallel. A vector using it must
// have every element written before it is read.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    using std::allocator<T>::allocator;
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        std::allocator_traits<std::allocator<T>>::construct(static_cast<std::allocator<T>&>(*this), p,
                                                            std::forward<Args>(args)...);
    }
};

// A vector whose resize(n) leaves its new elements unwritten (DefaultInitAllocator).
template <class T>
using UninitialisedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace clshade

// fuzz_vdb_new.cpp: operator new and delete for fuzz_vdb.
//
// OpenVDB allocates the size a file's compressed chunk claims
// (io::bloscFromStream, new char[]).  In a normal build an impossible claim
// makes operator new throw std::bad_alloc, OpenVDB's reader passes it on,
// and wisp exits 2 with "OpenVDB read failed: std::bad_alloc".  Under
// AddressSanitizer, operator new reports "out of memory" and ends the run
// instead, whatever allocator_may_return_null says, so the first such input
// stopped every .vdb campaign.  These forms throw std::bad_alloc for any
// request above the fuzz targets' memory ceiling (WISP_MAX_ALLOC, 256 MiB,
// fuzz_common.h), as the C++ library does when memory runs out, and take
// memory from malloc, which ASan still watches (overflows, use after free,
// leaks; only new/delete mismatches go unseen).  Every form is defined, so
// that no part of the sanitizer runtime's operator new is linked beside
// them; the executable exports them, so the OpenVDB module and OpenVDB
// itself call these.
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
constexpr std::size_t ceiling = 268435456; // fuzz_limit_memory's WISP_MAX_ALLOC

void *take(std::size_t n, std::size_t align)
{
    if (n > ceiling)
        return nullptr;
    if (n == 0)
        n = 1;
    if (align <= alignof(std::max_align_t))
        return std::malloc(n);
    return std::aligned_alloc(align, (n + align - 1) / align * align);
}

void *take_or_throw(std::size_t n, std::size_t align)
{
    void *p = take(n, align);
    if (!p)
        throw std::bad_alloc();
    return p;
}
} // namespace

void *operator new(std::size_t n) { return take_or_throw(n, 0); }
void *operator new[](std::size_t n) { return take_or_throw(n, 0); }
void *operator new(std::size_t n, std::align_val_t a) { return take_or_throw(n, std::size_t(a)); }
void *operator new[](std::size_t n, std::align_val_t a) { return take_or_throw(n, std::size_t(a)); }
void *operator new(std::size_t n, const std::nothrow_t &) noexcept { return take(n, 0); }
void *operator new[](std::size_t n, const std::nothrow_t &) noexcept { return take(n, 0); }
void *operator new(std::size_t n, std::align_val_t a, const std::nothrow_t &) noexcept
{
    return take(n, std::size_t(a));
}
void *operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t &) noexcept
{
    return take(n, std::size_t(a));
}

void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }
void operator delete(void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void *p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete[](void *p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete(void *p, std::align_val_t, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete[](void *p, std::align_val_t, const std::nothrow_t &) noexcept { std::free(p); }

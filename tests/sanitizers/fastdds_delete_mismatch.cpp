// AddressSanitizer: the one Fast DDS finding we cannot fix, skipped by its caller only.
//
// Fast DDS 2.9 (Debian libfastrtps2.9) deletes an RTPSReader through a sized operator
// delete whose size is not the allocated object's: ASan's new-delete-type-mismatch, at
// every process's exit (tests/sanitizers/README.md, entry "fastdds-rtpsreader"). ASan's
// suppression files cannot name this check (GCC 12 and clang 14: "failed to parse
// suppressions" for new_delete_type_mismatch), and ASAN_OPTIONS=new_delete_type_mismatch=0
// would switch it off for our code too. So this replaces the sized operator delete in the
// sanitizer build (SWARM_SANITIZE with address, GCC: libasan is a shared library, so this
// definition interposes it): a delete whose caller is code of libfastrtps goes to the
// unsized delete (ASan still checks it is a live heap block of new, only not its size);
// every other delete goes on to ASan's own sized delete, with the full check.
#include <dlfcn.h>
#include <link.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>

namespace {

struct TextRange {
  std::uintptr_t begin = 0, end = 0;
};

int find_fastrtps(dl_phdr_info* info, std::size_t, void* out) {
  if (!info->dlpi_name || !std::strstr(info->dlpi_name, "libfastrtps.so")) return 0;
  auto* r = static_cast<TextRange*>(out);
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const auto& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD || !(ph.p_flags & PF_X)) continue;
    r->begin = info->dlpi_addr + ph.p_vaddr;
    r->end = r->begin + ph.p_memsz;
  }
  return 1;
}

const TextRange& fastrtps_text() {
  static const TextRange r = [] {
    TextRange t;
    dl_iterate_phdr(find_fastrtps, &t);
    return t;
  }();
  return r;
}

using SizedDelete = void (*)(void*, std::size_t) noexcept;

}  // namespace

void operator delete(void* p, std::size_t size) noexcept {
  const auto caller = reinterpret_cast<std::uintptr_t>(__builtin_return_address(0));
  const TextRange& fr = fastrtps_text();
  if (caller >= fr.begin && caller < fr.end) {
    ::operator delete(p);
    return;
  }
  static const auto next = reinterpret_cast<SizedDelete>(dlsym(RTLD_NEXT, "_ZdlPvm"));
  next(p, size);
}

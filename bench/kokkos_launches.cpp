// A Kokkos Tools library that counts kernel launches (parallel_for, parallel_reduce, parallel_scan) and
// fences: load it with KOKKOS_TOOLS_LIBS=/path/libsphlsm_launches.so; sphlsm_launches() returns the counts so
// far and sphlsm_launches_by_name() writes them per kernel name (bench/launches.py calls both through
// ctypes).  Only the C interface of Kokkos Tools: no Kokkos header is needed.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

namespace {
uint64_t counts[4];    // for, reduce, scan, fence
std::map<std::string, uint64_t> by_name;
uint64_t launch(int kind, const char *name)
{
  by_name[name ? name : "?"]++;
  return ++counts[kind];
}
}    // namespace

extern "C" {
void sphlsm_launches(uint64_t out[4])
{
  for (int k = 0; k < 4; k++) out[k] = counts[k];
}

// "count name" lines of every kernel launched so far into path
int sphlsm_launches_by_name(const char *path)
{
  FILE *fp = std::fopen(path, "w");
  if (!fp) return 1;
  for (const auto &kv : by_name) std::fprintf(fp, "%llu %s\n", (unsigned long long) kv.second, kv.first.c_str());
  std::fclose(fp);
  return 0;
}

void kokkosp_init_library(const int, const uint64_t, const uint32_t, void *) {}
void kokkosp_finalize_library() {}
void kokkosp_begin_parallel_for(const char *name, const uint32_t, uint64_t *id) { *id = launch(0, name); }
void kokkosp_end_parallel_for(const uint64_t) {}
void kokkosp_begin_parallel_reduce(const char *name, const uint32_t, uint64_t *id) { *id = launch(1, name); }
void kokkosp_end_parallel_reduce(const uint64_t) {}
void kokkosp_begin_parallel_scan(const char *name, const uint32_t, uint64_t *id) { *id = launch(2, name); }
void kokkosp_end_parallel_scan(const uint64_t) {}
void kokkosp_begin_fence(const char *, const uint32_t, uint64_t *id) { *id = ++counts[3]; }
void kokkosp_end_fence(const uint64_t) {}
}

// The allocator the vdbake executable runs on: jemalloc (linked in place of glibc malloc), with
// transparent huge pages for its extents. A bake allocates two blocks per 8^3 leaf (node and
// value buffer) from many threads; with glibc malloc each thread arena grew page by page and
// allocation plus first-touch page faults were ~25% of an fBm bake's leaf loop (perf, 192^3,
// 1 thread). jemalloc's size classes and 2 MiB pages cut that by about half. Where the kernel
// has THP disabled the setting is ignored.

// jemalloc reads this symbol once, at its first allocation.
extern "C" {
extern const char* malloc_conf;
const char* malloc_conf = "thp:always,metadata_thp:auto";
}

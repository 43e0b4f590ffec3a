/* vdb_preflight.h: the check of a .vdb file's every length before OpenVDB
 * reads it (part of the OpenVDB module, libwisp_vdb.so; C++).
 *
 * OpenVDB 10 trusts the file: it allocates what a string or a chunk claims,
 * loops over the tile counts a root claims, and reads a chunk stored
 * uncompressed into its node's buffer before it compares the chunk's size
 * with the buffer's (io::bloscFromStream, io::unzipFromStream: a heap
 * overflow found by fuzz_vdb).  vdb_preflight walks the file as OpenVDB's
 * reader will, byte for byte, down to every node's and leaf's chunk
 * header, and refuses the file at the first length that the reader would
 * follow out of its buffer, its grid or the file. */
#ifndef WISP_VDB_PREFLIGHT_H
#define WISP_VDB_PREFLIGHT_H

#include <set>
#include <string>

struct vdb_preflight_result {
    /* "" when OpenVDB may read the file; else what is wrong and where,
     * for a message that names the file. */
    std::string error;
    /* Names of the grids whose trees the walk could not check (a type
     * other than OpenVDB's standard trees, such as points, or an instance
     * of such a grid): their trees must not be read, only their metadata
     * and transforms.  A stream-written file (no grid offsets), which
     * OpenVDB reads whole, is refused instead when it holds one. */
    std::set<std::string> unchecked;
};

vdb_preflight_result vdb_preflight(const char *path);

#endif

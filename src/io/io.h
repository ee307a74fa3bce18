/*
 * io.h - the io module's interface, one header per concern, included here
 * together for the modules that use several:
 *   io_doc.h      YAML documents, JSON Schema, the JSON writer, job and soil
 *                 documents, whole-file reads
 *   io_image.h    PNG, JPEG and TIFF images, SVG charts
 *   io_store.h    the SQLite results database, HDF5/XDMF run files
 *   io_archive.h  study archives
 * A file that needs one concern includes that header alone.
 */
#ifndef SUFFSIM_IO_H
#define SUFFSIM_IO_H

#include "io_archive.h"
#include "io_doc.h"
#include "io_image.h"
#include "io_store.h"

#endif /* SUFFSIM_IO_H */

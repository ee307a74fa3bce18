/*
 * yaml_int.h - private to the YAML documents of io (yaml.c, the parser, and
 * doc.c, the document API): the document itself, its node arena and the
 * scalar resolution both need.
 */
#ifndef SUFFSIM_IO_YAML_INT_H
#define SUFFSIM_IO_YAML_INT_H

#include "io_doc.h"

#include <stddef.h>

struct io_doc {
    char *file;
    char *text;
    size_t text_len;
    io_node *root;
    io_node **nodes; /* arena: every node, for freeing */
    size_t nnodes;
    size_t capnodes;
};

/* A new node of the document's arena (NULL past IO_YAML_MAX_NODES or out of
 * memory), freed with the document (doc.c). */
io_node *io_doc_node_new(io_doc *doc, io_kind kind);
/* Give a scalar node its kind and value from its text and tag (NULL: plain
 * resolution), the YAML 1.2 core schema (yaml.c). */
void io_yaml_resolve_scalar(io_node *n, const char *tag);

#endif

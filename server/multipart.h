/* server/multipart.h — the parts of a multipart/form-data body (RFC 7578), as curl -F sends
 * them: used by the measurement upload, a CSV part with its metadata part beside it. */
#ifndef SRV_MULTIPART_H
#define SRV_MULTIPART_H

#include <stddef.h>

/* 1 when content_type is multipart/form-data (any parameters). */
int srv_multipart_is(const char *content_type);

/* The content of part `name` (Content-Disposition: form-data; name="name") of body, whose
 * boundary is the boundary parameter of content_type. 1 and *data / *dlen (pointing into
 * body) when found; 0 when there is no such part; -1 when the body or the boundary is
 * malformed (no boundary parameter, no opening or closing delimiter). */
int srv_multipart_part(const char *content_type,
                       const char *body,
                       size_t len,
                       const char *name,
                       const char **data,
                       size_t *dlen);

#endif

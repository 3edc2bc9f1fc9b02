// BodySource is an interface; this file anchors its vtable in one object file.
#include "rhp/acquire/body_source.h"

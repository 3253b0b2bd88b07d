//! OBJ loading (to be written).

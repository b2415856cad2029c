//! nao-exec

//! Lossless s-expression layer: atoms, lists, comments, with spans.

//! adkra

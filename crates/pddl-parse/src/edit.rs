//! Edits on parsed files, written back canonically or span-preserving.

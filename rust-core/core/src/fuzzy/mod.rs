//! Fuzzy inference with fuzzylite's semantics, read from and written to FLL.

//! Configuration: every shipped file validates; bad inputs give located diagnostics.

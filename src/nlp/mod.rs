//! A solver-agnostic sparse NLP built from small blocks, with AD derivatives.

//! The Ipopt backend (system library, C interface).

mod ffi;

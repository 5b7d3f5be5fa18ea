//! IPOPT backend (in progress).

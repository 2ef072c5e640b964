//! Finite element solver: plane-strain block, frictional contact, test steps (Section 3.3.1).

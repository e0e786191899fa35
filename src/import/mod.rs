//! SymPy import (in progress).

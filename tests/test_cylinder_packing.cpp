// SPDX-License-Identifier: MIT
// Placeholder: tests of the cylinder packing generator.

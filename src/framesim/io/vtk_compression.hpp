#pragma once
/// How the arrays of a VTK XML file are stored.

namespace framesim::io {

/// NONE: raw bytes. ZLIB: zlib-compressed blocks in VTK's vtkZLibDataCompressor layout, which ParaView reads as
/// they are (io/vtk_appended_data.hpp).
enum class VtkCompression { NONE, ZLIB };

} // namespace framesim::io

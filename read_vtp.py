import sys
import vtk
for name in sys.argv[1:]:
  r = vtk.vtkXMLPolyDataReader()
  r.SetFileName(name)
  r.Update()
  if r.GetErrorCode() != 0:
    sys.exit("vtk reader error %d" % r.GetErrorCode())
  d = r.GetOutput()
  with open(name + ".read.txt", "w") as out:
      out.write("points %d\n" % d.GetNumberOfPoints())
      out.write("verts %d\n" % d.GetNumberOfVerts())
      pts = d.GetPoints().GetData()
      out.write("Points %d %s %s\n" % (pts.GetNumberOfComponents(), pts.GetDataTypeAsString().replace(" ", "_"),
                " ".join(repr(pts.GetValue(k)) for k in range(pts.GetNumberOfValues()))))
      pd = d.GetPointData()
      for a in range(pd.GetNumberOfArrays()):
          arr = pd.GetArray(a)
          out.write("%s %d %s %s\n" % (arr.GetName(), arr.GetNumberOfComponents(), arr.GetDataTypeAsString().replace(" ", "_"),
                    " ".join(repr(arr.GetValue(k)) for k in range(arr.GetNumberOfValues()))))

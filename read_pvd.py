import sys, os
import xml.etree.ElementTree as ET
import vtk
root = ET.parse(sys.argv[1]).getroot()
assert root.get("type") == "Collection", root.get("type")
with open(sys.argv[2], "w") as out:
    for ds in root.iter("DataSet"):
        path = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), ds.get("file"))
        r = vtk.vtkXMLPolyDataReader()
        r.SetFileName(path)
        r.Update()
        out.write("%s %s %d\n" % (repr(float(ds.get("timestep"))), ds.get("file"), r.GetOutput().GetNumberOfPoints()))

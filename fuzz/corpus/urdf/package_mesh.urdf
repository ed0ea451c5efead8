<robot name="t"><link name="a"><collision><geometry><mesh filename="package://arm/meshes/a.stl" scale="1 1 1"/></geometry></collision></link></robot>

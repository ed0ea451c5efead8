<robot name="t" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="l" value="0.3"/><link name="a"><visual><geometry><box size="${l} 1 1"/></geometry></visual></link></robot>

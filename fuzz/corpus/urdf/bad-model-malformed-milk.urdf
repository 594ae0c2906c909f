<robot name='milk'><link name='milk'>

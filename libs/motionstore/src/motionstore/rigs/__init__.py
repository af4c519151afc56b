"""Users' own rigs (skeletons to retarget onto): the table, the repository, storing and deleting one."""

vim.filetype.add({ extension = { coplan = 'coplan' } })

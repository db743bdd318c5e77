-- ctask support for Neovim's built-in LSP client: `.ctask` files get the `ctask` filetype
-- and a `ctask lsp` client (diagnostics, hover, go to definition, references, rename,
-- symbols, completion, formatting). Works with Neovim 0.7 and later.
--
-- Put this file on your 'runtimepath' as lua/ctask.lua (or anywhere on package.path) and
-- call, from init.lua:
--
--   require('ctask').setup()                                  -- `ctask` on PATH
--   require('ctask').setup({ cmd = { '/path/to/ctask', 'lsp' } })
local M = {}

function M.setup(opts)
  opts = opts or {}
  local cmd = opts.cmd or { 'ctask', 'lsp' }
  local group = vim.api.nvim_create_augroup('ctask', { clear = true })

  -- An autocommand rather than vim.filetype.add, which Neovim 0.7 only honours with
  -- filetype.lua switched on.
  vim.api.nvim_create_autocmd({ 'BufRead', 'BufNewFile' }, {
    group = group,
    pattern = '*.ctask',
    command = 'setfiletype ctask',
  })

  -- Neovim 0.7 has no vim.lsp.start: keep one client per project directory by hand.
  local clients = {}

  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = 'ctask',
    callback = function(args)
      local buf = args.buf
      vim.bo[buf].commentstring = '// %s'
      local root = vim.fn.fnamemodify(vim.api.nvim_buf_get_name(buf), ':p:h')
      local config = { name = 'ctask', cmd = cmd, root_dir = root }
      if vim.lsp.start then
        vim.lsp.start(config, { bufnr = buf })
        return
      end
      local id = clients[root]
      if id == nil or vim.lsp.get_client_by_id(id) == nil then
        id = vim.lsp.start_client(config)
        clients[root] = id
      end
      if id then
        vim.lsp.buf_attach_client(buf, id)
      end
    end,
  })
end

return M
